#include "data/dataset/manifest.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "data/dataset/adapters.h"
#include "tests/data/dataset/dataset_fixtures.h"

namespace sa {
namespace {

std::string manifest_error(const std::string& path) {
  try {
    read_manifest(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Manifest, ReadsPathsRelativeToTheManifest) {
  test::TempDir dir;
  std::string path = test::make_generic_dataset(dir / "data", 2);
  Manifest m = read_manifest(path);
  EXPECT_EQ(m.name, "fixture");
  EXPECT_DOUBLE_EQ(m.metres_per_unit(), 0.01);
  ASSERT_EQ(m.sessions.size(), 2u);
  EXPECT_EQ(m.sessions[1].id, "s01");
  EXPECT_EQ(m.sessions[1].people[1].bvh, dir / "data/s01_b.bvh");
  // Written elsewhere and read back: the same files.
  write_manifest(dir / "other/m.yaml", m);
  Manifest back = read_manifest(dir / "other/m.yaml");
  EXPECT_EQ(back.sessions[1].people[1].bvh, m.sessions[1].people[1].bvh);
  EXPECT_EQ(back.sessions[1].people[1].audio, m.sessions[1].people[1].audio);
}

TEST(Manifest, ErrorsNameTheKey) {
  test::TempDir dir;
  test::write_text(dir / "a.wav", "x");
  test::write_text(dir / "m1.yaml", "name: x\nlength_unit: furlong\nsessions: []\n");
  EXPECT_NE(manifest_error(dir / "m1.yaml").find("length_unit: expected cm|m|inch, got 'furlong'"),
            std::string::npos);
  test::write_text(dir / "m2.yaml",
                   "name: x\nlength_unit: cm\nsessions:\n  - id: s\n    people:\n"
                   "      - {bvh: nope.bvh, audio: a.wav}\n");
  EXPECT_NE(
      manifest_error(dir / "m2.yaml").find("sessions[0].people[0].bvh: no such file 'nope.bvh'"),
      std::string::npos);
  test::write_text(dir / "m3.yaml",
                   "name: x\nlength_unit: cm\nsessions:\n  - id: s\n    poeple: []\n");
  EXPECT_NE(manifest_error(dir / "m3.yaml").find("sessions[0].poeple: unknown key"),
            std::string::npos);
  test::write_text(
      dir / "m4.yaml",
      "name: x\nlength_unit: cm\nsessions:\n  - id: s\n    people:\n      - {audio: a.wav}\n");
  EXPECT_NE(manifest_error(dir / "m4.yaml").find("no person has a bvh"), std::string::npos);
  EXPECT_NE(manifest_error(dir / "missing.yaml").find("cannot open manifest"), std::string::npos);
}

TEST(Adapters, MatchPatternCapturesPlaceholders) {
  test::TempDir dir;
  test::write_text(dir / "PXB/scene01_audio.wav", "");
  test::write_text(dir / "PXB/scene01_other.wav", "");
  test::write_text(dir / "RLW/scene07_audio.wav", "");
  auto all = match_pattern(dir.path(), "{speaker}/{scene}_audio.wav");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].values, (std::vector<std::string>{"PXB", "scene01"}));
  auto only = match_pattern(dir.path(), "{speaker}/{scene}_audio.wav", {{"speaker", {"RLW"}}});
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].values[1], "scene07");
}

TEST(Adapters, PhotorealLayout) {
  test::TempDir dir;
  test::make_photoreal_tree(dir / "root", 3);
  AdapterOptions o;
  o.layout = "photoreal";
  o.root = dir / "root";
  Manifest m = build_manifest(o);
  ASSERT_EQ(m.sessions.size(), 3u);
  EXPECT_EQ(m.sessions[0].id, "PXB_scene00");
  ASSERT_EQ(m.sessions[0].people.size(), 2u);
  EXPECT_EQ(m.sessions[0].people[0].audio_channel, 0);
  EXPECT_TRUE(m.sessions[0].people[1].bvh.empty());
  EXPECT_EQ(m.sessions[0].people[1].audio_channel, 1);
}

TEST(Adapters, InteractLayoutPairsPeopleAndFindsStates) {
  test::TempDir dir;
  test::make_interact_tree(dir / "root", 2);
  AdapterOptions o;
  o.layout = "interact";
  o.root = dir / "root";
  Manifest m = build_manifest(o);
  ASSERT_EQ(m.sessions.size(), 2u);
  EXPECT_EQ(m.sessions[1].id, "seq01");
  ASSERT_EQ(m.sessions[1].people.size(), 2u);
  EXPECT_EQ(m.sessions[1].people[1].bvh, dir / "root/seq01/B.bvh");
  EXPECT_EQ(m.sessions[1].people[1].states, dir / "root/seq01/B_states.csv");
  o.root = dir / "nothing";
  EXPECT_THROW(build_manifest(o), InputError);
}

// A GENEA 2023 release tree: trn and val with both people's BVH, WAV and TSV; tst without the
// main agent's motion. One session per conversation, transcripts merged into the project's
// word format, the release's splits kept.
TEST(Adapters, Genea2023LayoutThroughTheCli) {
  test::TempDir dir;
  const std::string root = dir / "genea";
  for (const char* split : {"trn", "val", "tst"}) {
    for (const char* role : {"main-agent", "interloctr"}) {
      const std::string stem = fmt::format("{}_2023_v0_000_{}", split, role);
      const bool main = std::string(role) == "main-agent";
      if (!(std::string(split) == "tst" && main))
        test::write_text(fmt::format("{}/{}/{}/bvh/{}.bvh", root, split, role, stem),
                         test::make_twh_like_bvh_text(481, 30));
      test::write_tone_wav(fmt::format("{}/{}/{}/wav/{}.wav", root, split, role, stem),
                           main ? 220 : 330, 16.0);
      test::write_text(fmt::format("{}/{}/{}/tsv/{}.tsv", root, split, role, stem),
                       main ? "0.5\t0.9\thello\n2.0\t2.4\tthere\n" : "1.0\t1.5\tyes\n");
    }
  }
  const std::string out = dir / "m/genea.yaml";
  auto r = test::run_shell(test::cli() + " dataset manifest --layout genea " + root + " --out " +
                           out + " --keep-splits");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Manifest m = read_manifest(out);
  ASSERT_EQ(m.sessions.size(), 3u);
  EXPECT_EQ(m.sessions[0].id, "trn_000");
  EXPECT_EQ(m.sessions[0].split, "train");
  EXPECT_EQ(m.sessions[1].id, "tst_000");
  EXPECT_EQ(m.sessions[1].split, "test");
  EXPECT_TRUE(m.sessions[1].people[0].bvh.empty());  // the hidden main agent: audio only
  EXPECT_EQ(m.sessions[2].split, "val");
  ASSERT_EQ(m.sessions[0].people.size(), 2u);
  EXPECT_NE(m.sessions[0].people[1].bvh.find("interloctr/bvh/trn_2023_v0_000_interloctr.bvh"),
            std::string::npos);
  auto words = nlohmann::json::parse(test::read_text(m.sessions[0].transcript));
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(words[0]["word"], "hello");
  EXPECT_EQ(words[1]["word"], "yes");
  EXPECT_EQ(words[1]["speaker"], "b");
  EXPECT_DOUBLE_EQ(words[2]["start"].get<double>(), 2.0);
  // The manifest preprocesses: the release's splits, the TWH rig, mirroring on.
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\ndata: {manifest: " + out +
                                       ", store: " + (dir / "s.h5") + "}\n");
  r = test::run_shell(test::cli() + " preprocess --config " + (dir / "c.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the manifest's own splits"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("features' root b_root"), std::string::npos) << r.output;
  // A bad transcript line is named by file and line.
  test::write_text(root + "/val/interloctr/tsv/val_2023_v0_000_interloctr.tsv",
                   "1.0\t1.5\tyes\n2.0 2.5 no\n");
  r = test::run_shell(test::cli() + " dataset manifest --layout genea " + root + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("val_2023_v0_000_interloctr.tsv:2: expected start<TAB>end<TAB>word"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace sa
