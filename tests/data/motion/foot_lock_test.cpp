// Known answers for infer.foot_lock (data/motion/foot_lock.h): a standing body that drifts on
// the floor is held where its feet were planted; a step (feet fast) moves it as sampled; a foot
// off the floor is not planted.
#include "data/motion/foot_lock.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data/dataset/synthetic.h"
#include "data/motion/joint_sets.h"

namespace sa {
namespace {

// The synthetic body at rest, its root at x(f) on the floor.
template <typename X>
Motion standing(int frames, X x) {
  Motion m;
  m.skeleton = synthetic_skeleton();
  m.frames = frames;
  m.fps = 30;
  m.rotations.assign(size_t(frames) * m.skeleton.size(), Eigen::Quaterniond::Identity());
  for (int f = 0; f < frames; ++f)
    m.root_positions.emplace_back(x(f), m.skeleton.offsets[0].y(), 0);
  return m;
}

std::vector<int> feet_of(const Skeleton& s) {
  const JointSets js = joint_sets(s);
  return {js.foot[0], js.foot[1]};
}

TEST(FootLock, AStandingBodyThatDriftsIsHeldWhereItsFeetWerePlanted) {
  auto drift = [](int f) { return 0.3 + 0.01 * f / 30.0; };  // 1 cm/s
  Motion m = standing(61, drift);
  const FootLockReport r = lock_planted_feet(m, feet_of(m.skeleton), {0.2, 0.05, 0.0});
  EXPECT_EQ(r.frames_planted, 61);
  EXPECT_NEAR(r.slide_before, 0.01, 1e-9);
  EXPECT_NEAR(r.slide_after, 0.0, 1e-9);
  EXPECT_NEAR(r.max_shift, 0.02, 1e-9);  // the drift over 60 frames, undone
  for (int f = 0; f < m.frames; ++f) {
    EXPECT_NEAR(m.root_positions[f].x(), 0.3, 1e-9) << f;
    EXPECT_EQ(m.root_positions[f].y(), m.skeleton.offsets[0].y());
  }
  // Low-passed (0.25 s: 7.5 frames, the kernel 23 each side), a straight drift's shift is
  // itself away from the ends, which repeat.
  Motion s = standing(61, drift);
  lock_planted_feet(s, feet_of(s.skeleton), {});
  for (int f = 23; f <= 37; ++f) EXPECT_NEAR(s.root_positions[f].x(), 0.3, 1e-9) << f;
  EXPECT_GT(std::abs(s.root_positions[0].x() - 0.3), 5e-4);
}

TEST(FootLock, AStepMovesTheBodyAsSampledAndItsFeetLandAnew) {
  // Drifting 1 cm/s, a 0.5 m step over frames 20-35 (1 m/s: the feet too fast to be planted),
  // drifting again.
  auto x = [](int f) {
    const double step = f <= 20 ? 0.0 : f >= 35 ? 0.5 : 0.5 * (f - 20) / 15.0;
    return 0.01 * f / 30.0 + step;
  };
  Motion m = standing(60, x);
  const auto planted = planted_feet(m, feet_of(m.skeleton), {});
  EXPECT_TRUE(planted[0][10]);
  EXPECT_FALSE(planted[0][27]);
  EXPECT_FALSE(planted[1][27]);
  lock_planted_feet(m, feet_of(m.skeleton), {0.2, 0.05, 0.0});
  // Before the step: held at frame 0's place; the step's own frames move as sampled from where
  // the body was held; after it, held where the feet landed.
  const double held = m.root_positions[0].x();
  EXPECT_NEAR(held, 0.0, 1e-12);
  EXPECT_NEAR(m.root_positions[19].x(), held, 1e-9);
  int landed = -1;
  for (int f = 21; f < 60 && landed < 0; ++f)
    if (planted[0][f] && planted[0][f - 1]) landed = f - 1;
  ASSERT_GT(landed, 34);
  const double shift = m.root_positions[27].x() - x(27);
  EXPECT_NEAR(m.root_positions[30].x() - m.root_positions[27].x(), x(30) - x(27), 1e-9);
  EXPECT_LT(shift, 0.0);  // the drift before the step, undone
  for (int f = landed; f < 60; ++f)
    EXPECT_NEAR(m.root_positions[f].x(), m.root_positions[landed].x(), 1e-9) << f;
}

TEST(FootLock, AFootOffTheFloorIsNotPlanted) {
  Motion m = standing(30, [](int) { return 0.0; });
  // The root raised 10 cm on frames 10-19: both feet more than 5 cm above their lowest.
  for (int f = 10; f < 20; ++f) m.root_positions[f].y() += 0.1;
  const auto planted = planted_feet(m, feet_of(m.skeleton), {});
  for (int f = 0; f < 30; ++f) EXPECT_EQ(planted[0][f], f < 10 || f >= 20) << f;
  // At height 0.15 m it is.
  EXPECT_TRUE(planted_feet(m, feet_of(m.skeleton), {0.2, 0.15})[0][15]);
}

}  // namespace
}  // namespace sa
