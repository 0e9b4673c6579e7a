#include "core/progress.h"

#include <gtest/gtest.h>

namespace sa {
namespace {

TEST(Progress, StatusLineShowsCountsRateAndEta) {
  Progress::force_mode(0);
  Progress p("train", 10, "steps");
  p.advance(4, "loss 0.5");
  std::string line = p.status_line();
  EXPECT_NE(line.find("train: 4/10 steps"), std::string::npos) << line;
  EXPECT_NE(line.find("steps/s"), std::string::npos) << line;
  EXPECT_NE(line.find("loss 0.5"), std::string::npos) << line;
  p.finish();
  Progress::force_mode(-1);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(4.25), "4.2s");
  EXPECT_EQ(format_duration(125), "2m05s");
  EXPECT_EQ(format_duration(3723), "1h02m03s");
  EXPECT_EQ(format_duration(-1), "?");
}

}  // namespace
}  // namespace sa
