#include "data/dataset/preprocess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "data/dataset/clip_store.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

const char* kPython = "/usr/bin/python3";

// The h5py reader's summary of a store, or null when h5py is missing.
nlohmann::json check_with_h5py(const std::string& store) {
  if (test::run_shell(std::string(kPython) + " -c 'import h5py'").exit_code != 0) return nullptr;
  auto r = test::run_shell(std::string(kPython) + " " + SA_SOURCE_DIR +
                           "/tests/data/dataset/check_store.py " + store);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return nullptr;
  return nlohmann::json::parse(r.output.substr(r.output.find('{')));
}

Config fixture_config(const test::TempDir& dir, const std::string& manifest) {
  Config c;
  c.data.manifest = manifest;
  c.data.store = dir / "out/store.h5";
  c.data.val_fraction = 0.25;
  c.data.test_fraction = 0.25;
  c.runtime.seed = 3;
  return c;
}

TEST(Preprocess, SplitsBySessionDeterministically) {
  Manifest m;
  for (int i = 0; i < 10; ++i) m.sessions.push_back({fmt::format("s{}", i), {}, "", ""});
  auto a = assign_splits(m, 0.2, 0.1, 7), b = assign_splits(m, 0.2, 0.1, 7);
  EXPECT_EQ(a, b);
  int val = 0, test = 0;
  for (auto& [k, v] : a) val += v == "val", test += v == "test";
  EXPECT_EQ(val, 2);
  EXPECT_EQ(test, 1);
}

// Stratified by each session's dominant state: 12 sessions (6 stand, 3 walk, 3 sit), 3 test
// and 2 val: the test split holds one of each state, and every state keeps train sessions.
TEST(Preprocess, StratifiedSplitsCoverEveryState) {
  Manifest m;
  std::map<std::string, std::string> strata;
  for (int i = 0; i < 12; ++i) {
    std::string id = fmt::format("s{:02}", i);
    m.sessions.push_back({id, {}, "", ""});
    strata[id] = i % 4 == 3 ? "sit" : i % 4 == 1 ? "walk" : "stand";
  }
  for (int64_t seed : {0, 1, 2, 3}) {
    auto split = assign_splits(m, 0.15, 0.25, seed, strata);
    EXPECT_EQ(split, assign_splits(m, 0.15, 0.25, seed, strata));
    std::map<std::string, std::map<std::string, int>> count;  // split -> state -> sessions
    for (auto& [id, sp] : split) ++count[sp][strata[id]];
    EXPECT_EQ(count["test"], (std::map<std::string, int>{{"sit", 1}, {"stand", 1}, {"walk", 1}}))
        << seed;
    int val = 0;
    for (auto& [st, n] : count["val"]) val += n;
    EXPECT_EQ(val, 2);
    for (const char* st : {"sit", "stand", "walk"}) EXPECT_GE(count["train"][st], 1) << st;
  }
}

TEST(Preprocess, GenericManifestStoreShapesSplitsAndStats) {
  test::TempDir dir;
  Config c = fixture_config(dir, test::make_generic_dataset(dir / "data", 4));
  PreprocessSummary s = preprocess(c);
  // 8 s at 30 fps = 240 usable frames: clips start at 0, 30, 60, 90. Two sessions train
  // (mirrored too), one val, one test, two people each.
  EXPECT_EQ(s.clips, 2 * 2 * 2 * 4 + 2 * 4 + 2 * 4);
  EXPECT_EQ(s.clips_per_split["train"], 32);
  EXPECT_EQ(s.motion_dim, 3 * 11 + 6);
  EXPECT_EQ(s.audio_dim, 82);
  ClipStore store(c.data.store);
  EXPECT_EQ(store.size(), 48);
  EXPECT_EQ(store.meta().joint_names.size(), 11u);
  EXPECT_EQ(store.meta().audio_features, "mel");
  auto std = store.motion_std();
  EXPECT_EQ(std.size(), 39u);
  for (float v : std) EXPECT_GE(v, 1e-4f);
  // No temporary file is left beside the store.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  nlohmann::json h5 = check_with_h5py(c.data.store);
  if (h5.is_null())
    SA_SKIP_WITHOUT_SETUP("python3-h5py missing: the independent check did not run");
  EXPECT_EQ(h5["clips"], 48);
  EXPECT_EQ(h5["frames"], 150);
  EXPECT_EQ(h5["splits"]["train"], 32);
  EXPECT_EQ(h5["splits"]["val"], 8);
  EXPECT_EQ(h5["splits"]["test"], 8);
  EXPECT_EQ(h5["mirrored"], 16);
  EXPECT_EQ(h5["offsets_shape"], nlohmann::json::array({11, 3}));
}

TEST(Preprocess, FailureLeavesTheOldStoreIntact) {
  test::TempDir dir;
  Config c = fixture_config(dir, test::make_generic_dataset(dir / "data", 2));
  preprocess(c);
  auto before = test::read_text(c.data.store);
  test::write_text(dir / "data/s01_b.bvh", "HIERARCHY\nROOT x\n{\n");  // now malformed
  EXPECT_THROW(preprocess(c), InputError);
  EXPECT_EQ(test::read_text(c.data.store), before);
}

TEST(Preprocess, InteractTreeWithStatesToStore) {
  test::TempDir dir;
  test::make_interact_tree(dir / "root", 3);
  auto r = test::run_shell(test::cli() + " dataset manifest --layout interact " + (dir / "root") +
                           " --out " + (dir / "interact.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Config c = fixture_config(dir, dir / "interact.yaml");
  c.data.val_fraction = c.data.test_fraction = 0;
  PreprocessSummary s = preprocess(c);
  EXPECT_EQ(s.clips, 3 * 2 * 2 * 4);
  ClipStore store(c.data.store);
  auto states = store.states();
  // The annotations: stand for the first 4 s, walk after (frame 240 at 60 fps = 4 s).
  EXPECT_EQ(states[0], 0);
  EXPECT_EQ(states[149], 1);  // clip 0, frame 149 = 4.97 s
  nlohmann::json h5 = check_with_h5py(c.data.store);
  if (!h5.is_null()) EXPECT_EQ(h5["states"], nlohmann::json::array({0, 1}));
  // Through the CLI, the resampling is said once for the dataset.
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\ndata:\n  manifest: " +
                                       (dir / "interact.yaml") + "\n  store: " + (dir / "i.h5") +
                                       "\n  val_fraction: 0\n  test_fraction: 0\n");
  r = test::run_shell(test::cli() + " preprocess --config " + (dir / "c.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("preprocess: 6 of 6 BVH files at 60 fps, resampled to data.fps 30"),
            std::string::npos)
      << r.output;
}

TEST(Preprocess, PhotorealTreeToStoreThroughTheCli) {
  test::TempDir dir;
  test::make_photoreal_tree(dir / "root", 3);
  auto r = test::run_shell(test::cli() + " dataset manifest --layout photoreal " + (dir / "root") +
                           " --out " + (dir / "photoreal.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\ndata:\n  manifest: " +
                                       (dir / "photoreal.yaml") + "\n  store: " + (dir / "p.h5") +
                                       "\n  val_fraction: 0\n  test_fraction: 0\n");
  r = test::run_shell(test::cli() + " preprocess --config " + (dir / "c.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "run/config.yaml"));
  ClipStore store(dir / "p.h5");
  EXPECT_EQ(store.size(), 3 * 2 * 4);  // one person with motion, mirrored
  // One person recorded a session: no clip has a partner's clip (model.partner_motion).
  for (int64_t j : store.partner_clips()) EXPECT_EQ(j, -1);
  // The partner audio is channel 1 (400 Hz), not the person's own channel 0 (250 Hz).
  auto self = store.read_rows("audio_self", 0, 1), partner = store.read_rows("audio_partner", 0, 1);
  double diff = 0;
  for (size_t i = 0; i < self.size(); ++i) diff += std::abs(self[i] - partner[i]);
  EXPECT_GT(diff, 1.0);
}

TEST(Preprocess, CliErrorsAreOneLine) {
  test::TempDir dir;
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\ndata: {manifest: " +
                                       (dir / "none.yaml") + ", store: " + (dir / "s.h5") + "}\n");
  auto r = test::run_shell(test::cli() + " preprocess --config " + (dir / "c.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("none.yaml: cannot open manifest"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sa
