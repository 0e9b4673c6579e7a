// Known answers for the kinematics breakdown (joint groups, difference norms, the hop-phase
// profile) and the constraint errors (gaze angle, root error) on motions built by hand.
#include "eval/breakdown.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "data/dataset/synthetic.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "eval/constraint_errors.h"

namespace sa::eval {
namespace {

TEST(Breakdown, JointGroupsCoverTheSkeletonOnce) {
  const Skeleton s = synthetic_skeleton();
  const JointSets js = joint_sets(s);
  const JointGroups g = joint_groups(s, js);
  ASSERT_EQ(g.names, (std::vector<std::string>{"torso_head", "arms", "hands", "legs_feet"}));
  std::map<std::string, std::string> group_of;
  size_t total = 0;
  for (size_t k = 0; k < g.names.size(); ++k) {
    for (int j : g.joints[k]) group_of[s.names[j]] = g.names[k];
    total += g.joints[k].size();
  }
  EXPECT_EQ(total, static_cast<size_t>(s.size()));
  EXPECT_EQ(group_of.size(), static_cast<size_t>(s.size()));
  EXPECT_EQ(group_of["Hips"], "torso_head");
  EXPECT_EQ(group_of["Spine1"], "torso_head");
  EXPECT_EQ(group_of["Neck"], "torso_head");
  EXPECT_EQ(group_of["Head"], "torso_head");
  EXPECT_EQ(group_of["LeftArm"], "arms");
  EXPECT_EQ(group_of["RightForeArm"], "arms");
  EXPECT_EQ(group_of["LeftHand"], "hands");
  EXPECT_EQ(group_of["LeftUpLeg"], "legs_feet");
  EXPECT_EQ(group_of["RightFoot"], "legs_feet");
}

TEST(Breakdown, DifferenceNormsOfACubicAndThePhaseOfASpike) {
  // One joint at x = (t)^3 m, t = f / 10 s at 10 fps: jerk 6 m/s^3 on every frame.
  const double fps = 10;
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(30, 3);
  for (int f = 0; f < 30; ++f) p(f, 0) = std::pow(f / fps, 3);
  Eigen::MatrixXd j = difference_norms(p, fps, 3), a = difference_norms(p, fps, 2);
  ASSERT_EQ(j.rows(), 27);
  ASSERT_EQ(a.rows(), 28);
  for (int f = 0; f < j.rows(); ++f) EXPECT_NEAR(j(f, 0), 6.0, 1e-9);
  EXPECT_NEAR(a(0, 0), 6 * 1 / fps, 1e-9);  // x'' = 6t at the middle frame t = 0.1 s
  // A step of 0.01 m at frame 40 of a still joint (1 fps): jerk rows 37, 38 and 39 touch it
  // (|+1|, |-3 + 1| and |3 - 3 + 1| x 0.01), at phases 18, 19 and 0 of hop 20 (row f: phase
  // f + 1); each phase holds two rows of the 57.
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(60, 3);
  for (int f = 40; f < 60; ++f) q(f, 0) = 0.01;
  PhaseProfile ph(20);
  ph.add(difference_norms(q, 1.0, 3), 0);
  auto m = ph.means();
  ASSERT_EQ(m.size(), 20u);
  EXPECT_NEAR(m[19], 0.5 * 0.02, 1e-12);
  EXPECT_NEAR(m[18], 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(m[0], 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(m[5], 0.0, 1e-12);
}

TEST(Breakdown, TheJoinsFigureSeesTheJoinNotTheDatasOwnPeaks) {
  // Every joint's jerk 1 m/s^3 on every row, 5 at phase 7 (a step of the data) and 2 at phase
  // 19 of hop 20 (a join): the largest phase is the step's, the join's figure the join's.
  const Skeleton s = synthetic_skeleton();
  const JointGroups g = joint_groups(s, joint_sets(s));
  const int J = s.size(), rows = 200;
  Eigen::MatrixXd jerk = Eigen::MatrixXd::Ones(rows, J), accel = Eigen::MatrixXd::Ones(rows, J);
  for (int f = 0; f < rows; ++f) {
    const int phase = (f + 1) % 20;  // PhaseProfile's row convention
    if (phase == 7) jerk.row(f).setConstant(5);
    if (phase == 19) jerk.row(f).setConstant(2);
  }
  const nlohmann::json k = kinematics_breakdown({{nullptr, &accel, &jerk, 0}}, g, s, 20);
  const auto& ph = k["jerk_by_phase"];
  EXPECT_EQ(ph["max_phase"], 7);
  EXPECT_NEAR(ph["max_over_median"].get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(ph["boundary_over_median"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(k["by_group"]["arms"]["jerk_phase_boundary_over_median"].get<double>(), 2.0, 1e-12);
  // Without a join peak the figure is 1: phases 18, 19 and 0 as the median.
  for (int f = 0; f < rows; ++f)
    if ((f + 1) % 20 == 19) jerk.row(f).setConstant(1);
  EXPECT_NEAR(kinematics_breakdown({{nullptr, &accel, &jerk, 0}}, g, s,
                                   20)["jerk_by_phase"]["boundary_over_median"]
                  .get<double>(),
              1.0, 1e-12);
}

TEST(Breakdown, SpeedPerGroupWithItsRatioToReal) {
  // Real: every joint 1 m/s. Generated: the arms at 0.5 m/s (damped), the rest at 2: the groups
  // and their ratios say so, the per-joint figures too.
  const Skeleton s = synthetic_skeleton();
  const JointGroups g = joint_groups(s, joint_sets(s));
  const int J = s.size(), rows = 40;
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(rows, J);
  Eigen::MatrixXd speed = 2 * ones;
  for (int j : g.joints[1]) speed.col(j).setConstant(0.5);
  const nlohmann::json real = kinematics_breakdown({{&ones, &ones, &ones, 0}}, g, s, 20);
  nlohmann::json gen = kinematics_breakdown({{&speed, &ones, &ones, 0}}, g, s, 20);
  add_breakdown_ratios(gen, real);
  EXPECT_NEAR(real["by_group"]["arms"]["speed"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(gen["by_group"]["arms"]["speed"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(gen["by_group"]["arms"]["speed_ratio_to_real"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(gen["by_group"]["torso_head"]["speed_ratio_to_real"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(gen["by_group"]["arms"]["accel_ratio_to_real"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(gen["speed_per_joint"][s.names[g.joints[1][0]]].get<double>(), 0.5, 1e-12);
  // Without speeds (a caller that has none) every group's speed is 0.
  nlohmann::json none = kinematics_breakdown({{nullptr, &ones, &ones, 0}}, g, s, 20);
  EXPECT_NEAR(none["by_group"]["arms"]["speed"].get<double>(), 0.0, 1e-12);
}

// The speed's percentiles per group, over every frame and joint: a hand still but for one stroke
// in ten frames has a mean far below its p95.
TEST(Breakdown, SpeedPercentilesPerGroupSeeTheStrokesTheMeanHides) {
  EXPECT_NEAR(percentile({3, 1, 2, 4}, 50), 2.5, 1e-12);  // numpy.percentile([1, 2, 3, 4], 50)
  EXPECT_NEAR(percentile({1, 2, 3, 4, 5}, 90), 4.6, 1e-12);
  EXPECT_NEAR(percentile({7}, 95), 7.0, 1e-12);
  EXPECT_EQ(percentile({}, 90), 0.0);
  const Skeleton s = synthetic_skeleton();
  const JointGroups g = joint_groups(s, joint_sets(s));
  const int J = s.size(), rows = 100;
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(rows, J);
  Eigen::MatrixXd speed = 0.1 * ones;
  for (int j : g.joints[2])  // hands: 2 m/s on rows 0, 10, 20, ...: a tenth of the frames
    for (int f = 0; f < rows; f += 10) speed(f, j) = 2.0;
  const nlohmann::json real = kinematics_breakdown({{&ones, &ones, &ones, 0}}, g, s, 0);
  nlohmann::json gen = kinematics_breakdown({{&speed, &ones, &ones, 0}}, g, s, 0);
  add_breakdown_ratios(gen, real);
  const auto& hands = gen["by_group"]["hands"];
  EXPECT_NEAR(hands["speed"].get<double>(), 0.1 * 0.9 + 2.0 * 0.1, 1e-12);
  // Sorted, the top tenth is 2.0, so p95 is 2.0; p90, at rank 0.9 (n - 1), lies a tenth of the
  // way from the last 0.1 (rank 0.9 n - 1) to the first 2.0: 0.29.
  const double n = double(rows * g.joints[2].size());
  const double at = 0.9 * (n - 1), below = 0.9 * n - 1;
  EXPECT_NEAR(hands["speed_p90"].get<double>(), 0.1 + (at - below) * 1.9, 1e-9);
  EXPECT_NEAR(hands["speed_p95"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(hands["speed_p95_ratio_to_real"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(gen["by_group"]["arms"]["speed_p90"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(gen["by_group"]["arms"]["speed_p90_ratio_to_real"].get<double>(), 0.1, 1e-12);
}

TEST(Breakdown, PerSessionFiguresSeeTheStillSessionThePoolHides) {
  // Real: a walking session (every joint's jerk 40) and a still one (1). Generated: the walk as
  // real, the still one's legs at 10 (jitter): pooled, the jerk ratio is 1.1 (46.2 / 41); per
  // session the still one reads 1 + 9 x (legs' share of the joints), its legs 10x.
  const Skeleton s = synthetic_skeleton();
  const JointGroups g = joint_groups(s, joint_sets(s));
  const int J = s.size(), rows = 30;
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(rows, J), walk = 40 * ones;
  Eigen::MatrixXd jitter = ones;
  for (int j : g.joints[3]) jitter.col(j).setConstant(10);
  const std::vector<std::string> ids = {"walk", "still", "still"};
  nlohmann::json real = {
      {"by_group", kinematics_breakdown({{&ones, &ones, &walk, 0}}, g, s, 0)["by_group"]}};
  real["by_session"] = session_breakdown(
      {{&ones, &ones, &walk, 0}, {&ones, &ones, &ones, 0}, {&ones, &ones, &ones, 150}}, ids, g, s);
  nlohmann::json gen = {{"by_group", real["by_group"]}};
  gen["by_session"] = session_breakdown(
      {{&ones, &ones, &walk, 0}, {&ones, &ones, &jitter, 0}, {&ones, &ones, &jitter, 150}}, ids, g,
      s);
  add_breakdown_ratios(gen, real);
  const double legs = double(g.joints[3].size()) / J;
  EXPECT_EQ(real["by_session"]["still"]["person_clips"], 2);
  EXPECT_NEAR(real["by_session"]["walk"]["jerk"].get<double>(), 40.0, 1e-12);
  EXPECT_NEAR(real["by_session"]["still"]["jerk"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(gen["by_session"]["walk"]["jerk_ratio_to_real"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(gen["by_session"]["still"]["jerk_ratio_to_real"].get<double>(), 1 + 9 * legs, 1e-12);
  EXPECT_NEAR(gen["by_session"]["still"]["speed_ratio_to_real"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(
      gen["by_session"]["still"]["by_group"]["legs_feet"]["jerk_ratio_to_real"].get<double>(), 10.0,
      1e-12);
  EXPECT_NEAR(gen["by_session"]["still"]["by_group"]["arms"]["jerk_ratio_to_real"].get<double>(),
              1.0, 1e-12);
  EXPECT_FALSE(gen["by_session"]["still"]["by_group"]["arms"].contains("joints"));
  // Still real legs (the synthetic corpus's seated ones: 1e-13 m/s³): no ratio, not 1e13.
  Eigen::MatrixXd seated = ones;
  for (int j : g.joints[3]) seated.col(j).setConstant(1e-13);
  nlohmann::json seated_real = {{"by_group", real["by_group"]}};
  seated_real["by_session"] = session_breakdown({{&ones, &ones, &seated, 0}}, {"still"}, g, s);
  nlohmann::json seated_gen = {{"by_group", real["by_group"]}};
  seated_gen["by_session"] = session_breakdown({{&ones, &ones, &jitter, 0}}, {"still"}, g, s);
  add_breakdown_ratios(seated_gen, seated_real);
  EXPECT_TRUE(
      seated_gen["by_session"]["still"]["by_group"]["legs_feet"]["jerk_ratio_to_real"].is_null());
  EXPECT_GT(seated_gen["by_session"]["still"]["jerk_ratio_to_real"].get<double>(), 1.0);
  EXPECT_EQ(gen["by_session_jerk_ratio_max"]["session"], "still");
  EXPECT_NEAR(gen["by_session_jerk_ratio_max"]["value"].get<double>(), 1 + 9 * legs, 1e-12);
}

// Two people of the synthetic skeleton 1 m apart on X, both facing +Z at rest.
Motion standing(const Skeleton& s, double x, double head_yaw_deg, int frames) {
  Motion m;
  m.skeleton = s;
  m.fps = 30;
  m.frames = frames;
  m.rotations.assign(size_t(frames) * s.size(), Eigen::Quaterniond::Identity());
  const int head = s.find("Head");
  for (int f = 0; f < frames; ++f) {
    m.rot(f, head) =
        Eigen::Quaterniond(Eigen::AngleAxisd(head_yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()));
    m.root_positions.push_back(Eigen::Vector3d(x, s.offsets[0].y(), 0));
  }
  return m;
}

TEST(ConstraintErrors, GazeAngleAndRootErrorOfKnownPoses) {
  const Skeleton s = synthetic_skeleton();
  const Eigen::Vector3d forward = skeleton_forward(s, find_mirror_pairs(s));
  const double facing = heading(standing(s, 0, 0, 1), 0, forward);  // the rest heading
  // A at x = 0, B at x = 1: B is at heading 0 (+X) from A. A's head turned so that it faces
  // 30 degrees short of B; B's head faces A exactly.
  const double a_turn = -facing * 180 / M_PI + 30, b_turn = (M_PI - facing) * 180 / M_PI;
  Motion m[2] = {standing(s, 0, a_turn, 40), standing(s, 1, b_turn, 40)};
  SessionTargets t;
  t.gaze[0].push_back({10, 20});
  t.gaze[1].push_back({0, 50});  // clipped to the 40 frames
  SessionTargets::Move mv;
  mv.person = 1, mv.frame = 5, mv.x = 1.3, mv.z = 0.4, mv.yaw = facing + 0.2;
  t.moves.push_back(mv);
  ConstraintErrors e;
  add_constraint_errors(e, m, t, s.find("Head"), forward);
  auto j = e.to_json();
  EXPECT_EQ(j["gaze"]["frames"], 50);
  EXPECT_NEAR(j["gaze"]["angle_deg_a"].get<double>(), 30.0, 1e-6);
  EXPECT_NEAR(j["gaze"]["angle_deg_b"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(j["gaze"]["angle_deg"].get<double>(), 300.0 / 50, 1e-6);
  EXPECT_EQ(j["root"]["moves"], 1);
  EXPECT_NEAR(j["root"]["position_error_m"].get<double>(), 0.5, 1e-9);  // (0.3, 0.4)
  EXPECT_NEAR(j["root"]["yaw_error_deg"].get<double>(), 0.2 * 180 / M_PI, 1e-6);
  // The head's facing along an axis turned 30 degrees in the head's frame (a rig whose head bone
  // is yawed in its data, data/motion/head_axis.h): A now faces B, B 30 degrees off; the root's
  // error (the body's heading, forward_local) is unchanged.
  const Eigen::Vector3d turned =
      Eigen::AngleAxisd(-30 * M_PI / 180, Eigen::Vector3d::UnitY()) * forward;
  ConstraintErrors along;
  add_constraint_errors(along, m, t, s.find("Head"), forward, turned);
  auto k = along.to_json();
  EXPECT_NEAR(k["gaze"]["angle_deg_a"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(k["gaze"]["angle_deg_b"].get<double>(), 30.0, 1e-6);
  EXPECT_EQ(k["root"], j["root"]);
}

}  // namespace
}  // namespace sa::eval
