// `socialagent report --runs` (experiments/runs_report.h) on run folders whose figures are known:
// the table's final and best values, the median speed, the wall time and the config keys that
// differ; the figure's curves with a point per logged line, placed by the step and the log loss.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "tests/test_utils.h"

namespace sa {
namespace {

void write_run(const std::string& dir, double lr, double scale) {
  std::string lines;
  for (int k = 1; k <= 4; ++k) {
    lines += fmt::format(
        "{{\"step\":{},\"wall_time\":{},\"loss\":{},\"lr\":{},\"samples_per_s\":{}{}}}\n", 100 * k,
        1000 + 10 * k, scale / k, lr, 10 * k,
        k % 2 == 0 ? fmt::format(",\"val_loss\":{}", scale * (k == 2 ? 0.3 : 0.4)) : "");
  }
  test::write_text(dir + "/metrics.jsonl", lines);
  test::write_text(
      dir + "/config.yaml",
      fmt::format("run: {{name: x, dir: {}}}\ntrain: {{lr: {}, steps: 400}}\n", dir, lr));
}

TEST(RunsReport, TabulatesFinalFiguresAndPlotsEveryLoggedStep) {
  test::TempDir dir;
  write_run(dir / "a", 0.001, 1.0);
  write_run(dir / "b", 0.0005, 0.5);
  auto r = test::run_shell(test::cli() + " report --runs " + (dir / "a") + " --runs " +
                           (dir / "b") + " --out " + (dir / "runs.html"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Last loss 1/4, last val_loss 0.4, best 0.3 at step 200; samples/s 10..40: median 25; wall
  // time 1040 - 1010; train.lr differs, train.steps and the run's identity do not show.
  EXPECT_NE(r.output.find("| a | 400 | 0.25 | 0.4 | 0.3 (step 200) | 25 | 30 s | 0.001 |"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| b | 400 | 0.125 | 0.2 | 0.15 (step 200) | 25 | 30 s | 0.0005 |"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| train.lr |"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("train.steps"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("run.dir"), std::string::npos) << r.output;
  const std::string html = test::read_text(dir / "runs.html");
  for (const char* run : {"a", "b"}) {
    EXPECT_NE(html.find(fmt::format("class='loss' data-run='{}' data-points='4'", run)),
              std::string::npos);
    EXPECT_NE(html.find(fmt::format("class='val_loss' data-run='{}' data-points='2'", run)),
              std::string::npos);
  }
  // Run a's first point: step 100 of 400 a quarter across the plot (x 70 to 700), loss 1 at
  // the top of a log range from 10^-1 to 10^0 (y 20 to 370).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(html, m, std::regex("data-log10-range='([-0-9.]+) ([-0-9.]+)'")));
  EXPECT_EQ(m[1].str(), "-1");
  EXPECT_EQ(m[2].str(), "0");
  EXPECT_NE(html.find("data-run='a' data-points='4' points='227.5,20.0 "), std::string::npos);
  // A folder that is not a run: one line, exit 2, no page.
  r = test::run_shell(test::cli() + " report --runs " + (dir / "a") + " --runs " + (dir / "none") +
                      " --out " + (dir / "bad.html"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("none/metrics.jsonl"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.html"));
}

}  // namespace
}  // namespace sa
