// The executable end to end: help, exit codes and one-line errors.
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

}  // namespace
}  // namespace sa
