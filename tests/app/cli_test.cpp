// The executable end to end: help, exit codes and one-line errors.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/test_utils.h"

namespace sa {
namespace {

using test::cli;
using test::count_lines;
using test::run_shell;

TEST(Cli, HelpListsSubcommands) {
  auto r = run_shell(cli() + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("train"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("config"), std::string::npos) << r.output;
}

TEST(Cli, UnknownCommandIsOneLineExit2) {
  auto r = run_shell(cli() + " frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("frobnicate"), std::string::npos);
}

TEST(Cli, MissingConfigFileIsOneLineExit2) {
  auto r = run_shell(cli() + " train --config missing.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
}

TEST(Cli, BadConfigNamesTheKeyPath) {
  test::TempDir dir;
  test::write_text(dir / "bad.yaml", "train:\n  lr: [1]\n");
  auto r = run_shell(cli() + " train --config " + (dir / "bad.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("train.lr: expected a number"), std::string::npos) << r.output;
  test::write_text(dir / "unknown.yaml", "train:\n  learning_rate: 1\n");
  r = run_shell(cli() + " config --config " + (dir / "unknown.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("train.learning_rate: unknown key"), std::string::npos) << r.output;
}

TEST(Cli, ConfigPrintsResolvedValuesWithOverrides) {
  test::TempDir dir;
  test::write_text(dir / "c.yaml", "train: {lr: 1e-3}\n");
  auto r = run_shell(cli() + " config --config " + (dir / "c.yaml") + " --set train.lr=2e-4");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lr: 0.0002"), std::string::npos) << r.output;
}

// A three-joint BVH at 120 fps that the test writes itself (a user's clone has no
// ../shared/fixtures): 8 frames, the root moving and turning.
std::string write_small_bvh(const std::string& path) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    JOINT Head\n    {\n      OFFSET 0 20 0\n      CHANNELS "
      "3 Zrotation Xrotation Yrotation\n      End Site\n      {\n        OFFSET 0 10 0\n      }\n"
      "    }\n  }\n}\nMOTION\nFrames: 8\nFrame Time: 0.00833333\n";
  for (int f = 0; f < 8; ++f)
    text += fmt::format("{} 90 0 0 0 {} {} 0 0 0 {} 0\n", f, 2 * f, f, -f);
  test::write_text(path, text);
  return path;
}

// Numeric options are parsed from a named copy of their text: strtod's end pointer pointed
// into a destroyed temporary (AddressSanitizer: stack-use-after-scope in `dataset synthetic`;
// `bvh convert --fps`, `direct --duration` and `generate --seed` had the same pattern). Under
// scripts/test.sh --sanitize this test is the regression check; here it checks the answers.
TEST(Cli, NumericOptionsParseAndBadOnesNameTheirValue) {
  test::TempDir dir;
  const std::string bvh = write_small_bvh(dir / "walk.bvh");
  auto r =
      test::run_shell(test::cli() + " bvh convert " + bvh + " " + (dir / "w30.bvh") + " --fps 30");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(test::read_text(dir / "w30.bvh").find("Frame Time: 0.0333333"), std::string::npos);
  r = test::run_shell(test::cli() + " bvh convert " + bvh + " " + (dir / "x.bvh") + " --fps 30x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'30x'"), std::string::npos) << r.output;
  test::write_text(dir / "w.json", R"([{"speaker":"a","word":"hi","start":0.2,"end":0.5}])");
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\n");
  r = test::run_shell(test::cli() + " direct --config " + (dir / "c.yaml") + " --transcript " +
                      (dir / "w.json") + " --duration 7.5 --out " + (dir / "d.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(test::read_text(dir / "d.json").find("\"rounds\""), std::string::npos);
  r = test::run_shell(test::cli() + " dataset synthetic --out " + (dir / "syn") +
                      " --sessions 1 --seconds 6 --seed 2x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--seed: expected a number >= 0, got '2x'"), std::string::npos)
      << r.output;
}

// The launcher (app/launcher.cpp): OpenMP waits passively unless the environment chose
// (libgomp's GOMP_SPINCOUNT shows it: 0 passive, 300000 its default, 3e10 active), and
// `bvh info` answers without LibTorch in the process.
TEST(Cli, LauncherMakesOpenMpWaitPassivelyUnlessTold) {
  auto r = test::run_shell("env -u OMP_WAIT_POLICY OMP_DISPLAY_ENV=VERBOSE " + test::cli() +
                           " --help 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << r.output;
  r = test::run_shell("OMP_WAIT_POLICY=ACTIVE OMP_DISPLAY_ENV=VERBOSE " + test::cli() +
                      " --help 2>&1");
  EXPECT_NE(r.output.find("GOMP_SPINCOUNT = '30000000000'"), std::string::npos) << r.output;
}

TEST(Cli, BvhInfoRunsWithoutLibTorch) {
  test::TempDir dir;
  const std::string bvh = write_small_bvh(dir / "walk.bvh");
  auto r = test::run_shell("LD_DEBUG=libs " + test::cli() + " bvh info " + bvh + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("\"joints\": 3"), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_EQ(r.output.find("libtorch"), std::string::npos);  // no library of LibTorch loaded
  r = test::run_shell(test::cli() + " bvh info /no/such.bvh");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("/no/such.bvh"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sa
