// glTF export (data/export/gltf_export.h) through `socialagent export`: the file's own structure
// read back (the GLB header and its JSON chunk), then three.js's GLTFLoader in headless Chromium
// against three.js's BVHLoader on the same two people (tests/experiments/glb_browser.mjs).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>

#include "data/motion/bvh.h"
#include "data/motion/motion.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

// The JSON chunk of a GLB (header: magic, version, length; then chunks of length, type, data).
nlohmann::json glb_json(const std::string& bytes) {
  EXPECT_GE(bytes.size(), 20u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  uint32_t version = 0, length = 0, chunk = 0;
  std::memcpy(&version, bytes.data() + 4, 4);
  std::memcpy(&length, bytes.data() + 8, 4);
  std::memcpy(&chunk, bytes.data() + 12, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(length, bytes.size());
  EXPECT_EQ(bytes.substr(16, 4), "JSON");
  return nlohmann::json::parse(bytes.substr(20, chunk));
}

TEST(GltfExport, TwoPeopleOpenInThreeJsWhereTheirBvhPutsThem) {
  test::TempDir dir;
  auto r = test::run_shell(test::cli() + " dataset synthetic --out " + (dir / "syn") +
                           " --sessions 2 --seconds 6 --seed 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string a = dir / "syn/s01_a.bvh", b = dir / "syn/s01_b.bvh", out = dir / "scene.glb";
  r = test::run_shell(test::cli() + " export --motion " + a + " --motion " + b + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = glb_json(test::read_text(out));
  const Motion m = bvh_to_motion(read_bvh(a));
  int ends = 0;
  for (const auto& e : m.skeleton.end_sites) ends += e.has_value();
  EXPECT_EQ(j["nodes"].size(), 2 * (1 + m.joints() + ends));
  EXPECT_EQ(j["scenes"][0]["nodes"].size(), 2u);
  EXPECT_EQ(j["nodes"][0]["name"], "s01_a");
  EXPECT_EQ(j["nodes"][1]["name"], m.skeleton.names[0]);  // the joints' names kept
  // Where the head faces: the rig's left arm is at +X, so its forward is left × up = +Z.
  EXPECT_EQ(j["nodes"][0]["extras"]["head"], "Head");
  EXPECT_EQ(j["nodes"][0]["extras"]["forward"], nlohmann::json({0.0, 0.0, 1.0}));
  ASSERT_EQ(j["animations"].size(), 1u);
  // Per person: a rotation for every joint, the root's translation and each moving one's.
  EXPECT_EQ(j["animations"][0]["channels"].size(), 2 * (m.joints() + 1 + m.translated_count()));
  SA_SKIP_WITHOUT_BROWSER("the browser half");
  r = test::run_shell("node " + std::string(SA_SOURCE_DIR) + "/tests/experiments/glb_browser.mjs " +
                      out + " " + a + " " + b);
  std::printf("%s\n", r.output.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto g = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(g["people"], nlohmann::json({"s01_a", "s01_b"}));
  EXPECT_LT(g["worst_m"].get<double>(), 1e-3);
  EXPECT_EQ(g["joints_compared"], 2 * 5 * m.joints());
  EXPECT_NEAR(g["duration_s"].get<double>(), (m.frames - 1) / m.fps, 1e-3);
}

TEST(GltfExport, BadInputIsOneLineExitTwoAndNothingWritten) {
  test::TempDir dir;
  test::write_text(dir / "noise.bvh", "not a BVH\n");
  const std::string out = dir / "scene.glb";
  for (const std::string& in : {std::string(dir / "missing.bvh"), std::string(dir / "noise.bvh")}) {
    auto r = test::run_shell(test::cli() + " export --motion " + in + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(fs::path(in).filename().string()), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace sa
