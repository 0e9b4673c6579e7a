// Known answers for infer.ground (data/motion/ground.h): the feet's lowest point through forward
// kinematics, End Sites included, and a lift that keeps it on the floor, eased, never short.
#include "data/motion/ground.h"

#include <gtest/gtest.h>

#include "data/dataset/synthetic.h"
#include "data/motion/joint_sets.h"

namespace sa {
namespace {

Motion standing(int frames, double drop_at_3) {
  Motion m;
  m.skeleton = synthetic_skeleton();
  m.frames = frames;
  const int J = m.skeleton.size();
  m.rotations.assign(size_t(frames) * J, Eigen::Quaterniond::Identity());
  for (int f = 0; f < frames; ++f)
    m.root_positions.emplace_back(0.2, m.skeleton.offsets[0].y() - (f == 3 ? drop_at_3 : 0), 0);
  return m;
}

std::vector<int> feet_of(const Skeleton& s) {
  const JointSets js = joint_sets(s);
  return {js.foot[0], js.foot[1]};
}

TEST(Ground, TheLowestFootPointIsTheToesEndSite) {
  // At rest the synthetic body's toe joint is 1 cm up and its End Site 5 cm ahead of it, level:
  // 0.95 - 0.05 - 0.42 - 0.42 - 0.05 = 0.01 m.
  Motion m = standing(5, 0.04);
  const std::vector<double> low = lowest_foot_points(m, feet_of(m.skeleton));
  ASSERT_EQ(low.size(), 5u);
  EXPECT_NEAR(low[0], 0.01, 1e-12);
  EXPECT_NEAR(low[3], -0.03, 1e-12);
  // The toe pitched down 90° about x: its End Site points down, 5 cm under the joint.
  const int toe = m.skeleton.find("LeftToeBase");
  ASSERT_GE(toe, 0);
  m.rot(1, toe) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(lowest_foot_points(m, feet_of(m.skeleton))[1], 0.01 - 0.05, 1e-12);
}

TEST(Ground, TheLiftCoversEverySinkingFrameAndEasesInAndOut) {
  std::vector<double> low(11, 0.05);
  low[5] = -0.02;
  const std::vector<double> none = floor_lift(std::vector<double>(11, 0.0), 0.0, 2);
  for (double v : none) EXPECT_EQ(v, 0.0);
  const std::vector<double> step = floor_lift(low, 0.0, 0);
  EXPECT_NEAR(step[5], 0.02, 1e-15);
  EXPECT_EQ(step[4], 0.0);
  // ease 2: the running maximum holds 0.02 on frames 3-7; the mean over 5 frames ramps.
  const std::vector<double> lift = floor_lift(low, 0.0, 2);
  const double expect[11] = {0, 0.004, 0.008, 0.012, 0.016, 0.02, 0.016, 0.012, 0.008, 0.004, 0};
  for (int f = 0; f < 11; ++f) EXPECT_NEAR(lift[f], expect[f], 1e-15) << f;
}

TEST(Ground, KeepFeetAboveFloorRaisesOnlyTheSinkingFramesRoot) {
  Motion m = standing(9, 0.04);
  const GroundReport r = keep_feet_above_floor(m, feet_of(m.skeleton), 0.0, 0);
  EXPECT_EQ(r.frames_lifted, 1);
  EXPECT_NEAR(r.max_lift, 0.03, 1e-12);
  EXPECT_NEAR(m.root_positions[3].y(), 0.95 - 0.04 + 0.03, 1e-12);
  EXPECT_NEAR(m.root_positions[2].y(), 0.95, 1e-12);
  EXPECT_NEAR(m.root_positions[3].x(), 0.2, 1e-15);  // the floor plan untouched
  for (double y : lowest_foot_points(m, feet_of(m.skeleton))) EXPECT_GE(y, -1e-12);
  // Eased: the neighbours rise too, the sinking frame by at least its depth.
  Motion e = standing(9, 0.04);
  const GroundReport re = keep_feet_above_floor(e, feet_of(e.skeleton), 0.0, 2);
  EXPECT_EQ(re.frames_lifted, 8);  // frames 0-7: a window of theirs meets frames 1-5; not 8
  for (double y : lowest_foot_points(e, feet_of(e.skeleton))) EXPECT_GE(y, -1e-12);
}

}  // namespace
}  // namespace sa
