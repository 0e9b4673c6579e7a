#include "infer/pacer.h"

#include <gtest/gtest.h>

namespace sa {
namespace {

using Kind = PaceChange::Kind;

PacerOptions options() {
  PacerOptions o;
  o.hop = 21, o.max_hop = 45, o.ddim_steps = 8, o.min_steps = 4;
  return o;
}

TEST(Pacer, BehindTakesFewerStepsThenALongerHop) {
  Pacer p(options());
  const double fps = 30;
  PaceChange c = p.after_round(true, 0.9, fps);
  EXPECT_EQ(c.kind, Kind::kFewerSteps);
  EXPECT_EQ(c.from, 8);
  EXPECT_EQ(c.to, 5);  // two thirds
  EXPECT_TRUE(c.behind());
  EXPECT_EQ(p.after_round(true, 0.9, fps).to, 4);  // not under the fewest
  c = p.after_round(true, 0.9, fps);
  EXPECT_EQ(c.kind, Kind::kLongerHop);
  EXPECT_EQ(c.from, 21);
  EXPECT_EQ(c.to, 31);                              // half again
  EXPECT_EQ(p.after_round(true, 0.9, fps).to, 45);  // not past the longest
  c = p.after_round(true, 0.9, fps);
  EXPECT_EQ(c.kind, Kind::kAtLongestHop);
  EXPECT_TRUE(c.behind());
  EXPECT_EQ(p.hop(), 45);
  EXPECT_EQ(p.ddim_steps(), 4);
}

TEST(Pacer, StepsBackAfterTenEasyRoundsTheHopFirst) {
  Pacer p(options());
  const double fps = 30;
  for (int i = 0; i < 3; ++i) p.after_round(true, 1.0, fps);  // steps 8 -> 5 -> 4, hop 21 -> 31
  ASSERT_EQ(p.hop(), 31);
  ASSERT_EQ(p.ddim_steps(), 4);
  const double easy = 0.4 * 31 / fps, hard = 0.6 * 31 / fps;  // under / over half the hop
  for (int i = 0; i < 9; ++i) EXPECT_EQ(p.after_round(false, easy, fps).kind, Kind::kNone);
  // A round over half its hop starts the count again.
  EXPECT_EQ(p.after_round(false, hard, fps).kind, Kind::kNone);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(p.after_round(false, easy, fps).kind, Kind::kNone);
  PaceChange c = p.after_round(false, easy, fps);
  EXPECT_EQ(c.kind, Kind::kShorterHop);
  EXPECT_EQ(c.to, 21);  // two thirds, not under the configured hop
  EXPECT_FALSE(c.behind());
  for (int i = 0; i < 9; ++i) p.after_round(false, 0.1, fps);
  c = p.after_round(false, 0.1, fps);
  EXPECT_EQ(c.kind, Kind::kMoreSteps);
  EXPECT_EQ(c.from, 4);
  EXPECT_EQ(c.to, 7);  // half again and one
  for (int i = 0; i < 10; ++i) p.after_round(false, 0.1, fps);
  EXPECT_EQ(p.ddim_steps(), 8);  // not past the configured steps
  // At the configured setting nothing changes however easy the rounds.
  for (int i = 0; i < 30; ++i) EXPECT_EQ(p.after_round(false, 0.01, fps).kind, Kind::kNone);
}

TEST(Pacer, BoundsHoldForOddOptions) {
  PacerOptions o = options();
  o.min_steps = 20;  // more than the configured steps: steps never fall
  o.max_hop = 10;    // under the hop: the hop never grows
  Pacer p(o);
  EXPECT_EQ(p.after_round(true, 1, 30).kind, Kind::kAtLongestHop);
  EXPECT_EQ(p.ddim_steps(), 8);
  EXPECT_EQ(p.hop(), 21);
}

}  // namespace
}  // namespace sa
