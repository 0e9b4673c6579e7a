// The field's SMPL datasets through the whole pipeline (issue 48): trees that numpy writes in the
// exact layouts of BEAT2 (one person a take, SMPL-X, a Praat TextGrid) and Seamless Interaction
// (two participants an interaction, SMPL-H, is_valid gaps; tests/data/smpl/make_smpl_trees.py)
// go `dataset manifest` -> `preprocess` (the .npz read directly) -> `train-fgd` -> `train` ->
// `generate --split test` -> `evaluate`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/config.h"
#include "data/dataset/manifest.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

Config tiny_config(const std::string& dir, const std::string& manifest) {
  Config c;
  c.data.manifest = manifest;
  c.data.store = dir + "/store.h5";
  c.data.val_fraction = 0, c.data.test_fraction = 0.25;
  c.run.dir = dir + "/run";
  c.model.hidden = 32, c.model.blocks = 1, c.model.heads = 2, c.model.ff_mult = 2;
  c.train.batch_size = 4, c.train.steps = 30, c.train.val_every = 0;
  c.infer.ddim.steps = 4, c.infer.video = false;
  c.eval.clip_frames = 60, c.eval.fgd_window = 30, c.eval.fgd_hop = 10;
  c.eval.fgd_steps = 60, c.eval.fgd_latent = 8, c.eval.bootstrap = 50;
  return c;
}

class SmplPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::run_shell("/usr/bin/python3 -c 'import numpy'").exit_code != 0)
      SA_SKIP_WITHOUT_SETUP("needs /usr/bin/python3 with numpy (python3-numpy)");
    auto r = test::run_shell("/usr/bin/python3 " + std::string(SA_SOURCE_DIR) +
                             "/tests/data/smpl/make_smpl_trees.py " + dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }

  // Manifest, preprocess, train-fgd, train, generate --split test (the generator alone),
  // evaluate; returns metrics.json, `log` gets every command's output.
  nlohmann::json run(const std::string& layout, std::string& log) {
    const std::string d = dir_ / layout, manifest = d + "/m.yaml";
    auto r = test::run_shell(test::cli() + " dataset manifest --layout " + layout + " " +
                             (dir_ / layout) + " --out " + manifest);
    log += r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string cfg = d + "/c.yaml";
    test::write_text(cfg, dump_config(tiny_config(d, manifest)));
    for (const char* step : {" preprocess", " train-fgd", " train"}) {
      r = test::run_shell(test::cli() + step + " --config " + cfg);
      log += r.output;
      EXPECT_EQ(r.exit_code, 0) << step << "\n" << r.output;
    }
    r = test::run_shell(test::cli() + " generate --config " + cfg +
                        " --split test --no-agent --out " + d + "/gen");
    log += r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " + d +
                        "/gen --out " + d + "/eval");
    log += r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(test::read_text(d + "/eval/metrics.json"));
  }
  test::TempDir dir_;
};

TEST_F(SmplPipeline, Beat2TakesGoFromTheirTreeToMetricsWithTheirWords) {
  std::string log;
  const nlohmann::json j = run("beat2", log);
  const Manifest m = read_manifest(dir_ / "beat2/m.yaml");
  ASSERT_EQ(m.sessions.size(), 4u);
  ASSERT_EQ(m.sessions[0].people.size(), 2u);  // the take and a silent partner
  EXPECT_TRUE(m.sessions[0].people[1].bvh.empty());
  EXPECT_EQ(m.length_unit, "m");
  // The TextGrid's words are the transcript, the "words" tier's (not "phones").
  const auto words = nlohmann::json::parse(test::read_text(m.sessions[0].transcript));
  ASSERT_GT(words.size(), 5u);
  EXPECT_EQ(words[0]["word"], "w0");
  EXPECT_EQ(words[0]["speaker"], "a");
  ASSERT_EQ(j["systems"].size(), 3u);  // real, gen, gen raw
  for (const auto& sys : j["systems"]) {
    EXPECT_TRUE(sys["fgd"]["value"].is_number()) << sys["name"];
    EXPECT_TRUE(sys["fdd"]["value"].is_null()) << sys["name"];  // one person: n/a
  }
  // The director reads those words: its transcript comes from them, not voice activity.
  const std::string cfg = dir_ / "beat2/c.yaml";
  auto r = test::run_shell(test::cli() + " generate --config " + cfg + " --split test --out " +
                           (dir_ / "beat2/directed"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string test_id = j["sessions"][0].get<std::string>();
  const auto sj = nlohmann::json::parse(
      test::read_text(dir_ / ("beat2/directed/" + test_id + "/signals.json")));
  EXPECT_EQ(sj["transcript_source"], "words");
}

TEST_F(SmplPipeline, SeamlessInteractionsGoFromTheirTreeToMetricsWithTheirInvalidFramesLeftOut) {
  std::string log;
  const nlohmann::json j = run("seamless", log);
  const Manifest m = read_manifest(dir_ / "seamless/m.yaml");
  ASSERT_EQ(m.sessions.size(), 4u);
  EXPECT_EQ(m.sessions[0].id, "I00000582");
  ASSERT_EQ(m.sessions[0].people.size(), 2u);  // the two participants, by the interaction id
  EXPECT_NE(m.sessions[0].people[0].bvh.find("P0947.npz"), std::string::npos);
  EXPECT_NE(m.sessions[0].people[1].bvh.find("P0948.npz"), std::string::npos);
  // I00000582's participants have 30 frames not valid: the clips over them are left out, said.
  EXPECT_NE(log.find("30 of 360 frames marked not valid"), std::string::npos) << log;
  ASSERT_EQ(j["systems"].size(), 3u);
  const auto& gen = j["systems"][1];
  EXPECT_TRUE(gen["fdd"]["value"].is_number());  // two people: everything
  EXPECT_TRUE(gen["interaction"]["gaze_at_partner"]["value"].is_number());
  // A generated person back to Seamless' parameters: numpy reads them, and from-smpl of them
  // (the same neutral skeleton the store was made on) stands every joint where the BVH did.
  const std::string id = j["sessions"][0].get<std::string>();
  const std::string bvh = dir_ / ("seamless/gen/" + id + "/person_a.bvh");
  const std::string npz = dir_ / "seamless/back.npz", again = dir_ / "seamless/back.bvh";
  auto r = test::run_shell(test::cli() + " export --motion " + bvh + " --smpl " + npz +
                           " && /usr/bin/python3 -c \"import numpy as np; a = np.load('" + npz +
                           "'); assert a['smplh:body_pose'].shape[1:] == (21, 3); assert "
                           "a['smplh:left_hand_pose'].shape[1:] == (15, 3); assert "
                           "a['smplh:is_valid'].all(); print('numpy ok')\" && " +
                           test::cli() + " bvh from-smpl " + npz + " --out " + again);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("numpy ok"), std::string::npos) << r.output;
  EXPECT_LT(test::max_joint_distance(bvh, again), 1e-4);
}

// A TextGrid without a "words" tier is one line naming the file and the tiers it has, exit 2,
// and no manifest.
TEST_F(SmplPipeline, ATextGridWithoutWordsIsOneLineAndNoManifest) {
  const std::string grid = dir_ / "beat2/textgrid/1_wayne_0_1_1.TextGrid";
  std::string text = test::read_text(grid);
  for (size_t at; (at = text.find("\"words\"")) != std::string::npos;)
    text.replace(at, 7, "\"tokens\"");
  test::write_text(grid, text);
  const std::string out = dir_ / "beat2/bad.yaml";
  auto r = test::run_shell(test::cli() + " dataset manifest --layout beat2 " + (dir_ / "beat2") +
                           " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("1_wayne_0_1_1.TextGrid: no IntervalTier named 'words' (tiers: phones, "
                          "tokens)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace sa
