#include "data/manifest.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "data/adapters.h"
#include "tests/data/dataset_fixtures.h"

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

}  // namespace
}  // namespace sa
