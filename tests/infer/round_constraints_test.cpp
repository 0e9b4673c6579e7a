// The signals -> constraints translation of one round, against answers worked out by hand:
// where a gaze points in the person's canonical frame, a move's target and walking state, a
// nod's head path, imitation's frames, postures, and signals outside the round.
#include "infer/round_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace sa {
namespace {

// The second round of a 150-frame window at 30 fps with a hop of 75: frames 75..149 are new,
// the window starts at conversation frame 75 (2.5 s), so its new frames are 5.0-7.5 s.
// A stands at the origin facing top-view +v (world -z, yaw 90°); B 2 m in front of A, facing A.
RoundGeometry second_round() {
  RoundGeometry g;
  g.round = 1;
  g.start = 75;
  g.frames = 150;
  g.first_new = 75;
  g.fps = 30;
  g.place[0].yaw = M_PI / 2;
  g.place[1].yaw = -M_PI / 2;
  g.place[1].shift = Eigen::Vector3d(0, 0, -2);
  g.head_world[0] = Eigen::Vector3d(0, 1.6, 0);
  g.head_world[1] = Eigen::Vector3d(0, 1.6, -2);
  g.root_canonical[1] = Eigen::Vector2d(0.3, 0.1);
  g.heading_canonical[1] = M_PI / 2;
  return g;
}

GuidanceOptions eased(double ease_s) {
  GuidanceOptions o;
  o.ease_s = ease_s;
  return o;
}

Signal signal(SignalType type, int person, double start_s, double duration_s) {
  Signal s;
  s.type = type;
  s.person = person;
  s.start_s = start_s;
  s.duration_s = duration_s;
  return s;
}

TEST(RoundConstraints, GazePointsAtThePartnersHeadInTheOwnFrameWithEasedWeights) {
  SignalSet set;
  set.signals.push_back(signal(SignalType::kGaze, 0, 5.5, 1.0));  // frames 90..119 of the window
  RoundDirection d =
      signals_to_constraints(set, second_round(), eased(0.2), "stand");  // 6 frames of ease
  const RoundConstraints& c = d.constraints[0];
  EXPECT_FALSE(d.constraints[1].any());
  EXPECT_EQ(c.gaze_from, 90);
  EXPECT_EQ(c.gaze_to, 120);
  EXPECT_EQ(c.gaze_ease, 6);
  ASSERT_EQ(c.gaze_frames.size(), 36u);  // [90, 126): eased out over 6 frames after the end
  EXPECT_EQ(c.gaze_frames.front(), 90);
  EXPECT_EQ(c.gaze_frames.back(), 125);
  EXPECT_NEAR(c.gaze_weights.front(), 0.0740740741, 1e-9);  // smoothstep(1/6)
  EXPECT_DOUBLE_EQ(c.gaze_weights[10], 1.0);
  EXPECT_DOUBLE_EQ(c.gaze_weights.back(), 0.0);
  // B faces A: B's frame is A's turned by 180°, B's origin 2 m ahead of A (canonical +x).
  EXPECT_NEAR(std::cos(c.partner_yaw), -1.0, 1e-12);
  EXPECT_TRUE(c.partner_shift.isApprox(Eigen::Vector3d(2, 0, 0), 1e-12)) << c.partner_shift;
  // B's head is straight ahead of A: the first target is +x in A's frame.
  const auto& target = d.constraints_record[0]["target_first"];
  EXPECT_NEAR(target[0].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(target[2].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(d.constraints_record[0]["head_frames"], nlohmann::json({90, 120}));
  EXPECT_EQ(d.signals.size(), 1u);
  EXPECT_EQ(d.state[0], 0);
}

TEST(RoundConstraints, AMoveTargetsItsDisplacementAtTheWindowsEndAndWalks) {
  SignalSet set;
  Signal move = signal(SignalType::kMove, 1, 5.2, 0);  // starts at window frame 81
  move.forward_m = 1.0;
  move.left_m = 0.5;
  move.turn_deg = 90;
  set.signals.push_back(move);
  // A move that started in an earlier round's frames is that round's.
  Signal earlier = move;
  earlier.person = 0;
  earlier.start_s = 4.0;
  set.signals.push_back(earlier);
  const RoundGeometry g = second_round();
  RoundDirection d = signals_to_constraints(set, g, eased(0), "stand");
  EXPECT_FALSE(d.constraints[0].root);
  EXPECT_EQ(d.state[0], 0);
  const RoundConstraints& c = d.constraints[1];
  ASSERT_TRUE(c.root);
  EXPECT_EQ(c.root_frame, 149);
  EXPECT_EQ(c.root_from, 75);
  EXPECT_EQ(d.state[1], 1);
  // B faces canonical -z (heading 90°): forward 1 m is -z, left 0.5 m is -x.
  EXPECT_TRUE(c.root_start.isApprox(Eigen::Vector2d(0.3, 0.1)));
  EXPECT_NEAR(c.root_xz.x(), 0.3 - 0.5, 1e-12);
  EXPECT_NEAR(c.root_xz.y(), 0.1 - 1.0, 1e-12);
  EXPECT_NEAR(c.root_yaw, M_PI, 1e-12);
  // In the world: B's frame turned by -90° about +y and moved to (0, 0, -2).
  const auto& rec = d.constraints_record[0];
  const Eigen::Vector3d world =
      g.place[1].to_world(Eigen::Vector3d(c.root_xz.x(), 0, c.root_xz.y()));
  EXPECT_NEAR(rec["world_xz"][0].get<double>(), world.x(), 1e-12);
  EXPECT_NEAR(world.x(), 0.9, 1e-12);   // R_y(-90°) (x, z) = (-z, x): -(-0.9)
  EXPECT_NEAR(world.z(), -2.2, 1e-12);  // -2 + (-0.2)
  EXPECT_EQ(rec["world_frame"], 75 + 149);
  EXPECT_NEAR(rec["world_yaw_deg"].get<double>(), 90.0, 1e-9);
}

TEST(RoundConstraints, ANodDipsTheHeadUpToTenDegreesInItsOwnVerticalPlane) {
  SignalSet set;
  set.signals.push_back(signal(SignalType::kNod, 1, 5.0, 1.0));  // frames 75..104, no gaze
  RoundDirection d = signals_to_constraints(set, second_round(), eased(0), "stand");
  const RoundConstraints& c = d.constraints[1];
  ASSERT_EQ(c.head_frames.size(), 30u);
  EXPECT_TRUE(c.gaze_frames.empty());
  double largest = 0;
  for (size_t i = 0; i < c.head_targets.size(); ++i) {
    const Eigen::Vector3d& t = c.head_targets[i];
    EXPECT_NEAR(t.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t.z(), 0.0, 1e-12);  // about the lateral axis of straight ahead (+x)
    largest = std::max(largest, std::atan2(std::abs(t.y()), t.x()) * 180 / M_PI);
  }
  EXPECT_LE(largest, 10.0 + 1e-9);
  EXPECT_GT(largest, 7.0);
  // The envelope starts and ends at rest.
  EXPECT_NEAR(c.head_targets.front().y(), 0.0, 1e-12);
  EXPECT_LT(std::abs(c.head_targets.back().y()), 0.02);
  // While a gaze holds, the nod is about the direction to the partner: B to A's right here.
  SignalSet both;
  both.signals.push_back(signal(SignalType::kGaze, 0, 5.0, 2.0));
  both.signals.push_back(signal(SignalType::kNod, 0, 5.5, 1.0));
  RoundGeometry g = second_round();
  g.head_world[1] = Eigen::Vector3d(2, 1.6, 0);  // B now to A's right: canonical +z for A
  RoundDirection dn = signals_to_constraints(both, g, eased(0), "stand");
  const auto& nod = dn.constraints_record[1];
  EXPECT_EQ(nod["kind"], "nod");
  EXPECT_NEAR(nod["target_first"][2].get<double>(), 1.0, 1e-12);
}

TEST(RoundConstraints, ImitationPosturesAndSignalsOutsideTheRound) {
  SignalSet set;
  set.posture[0] = "sit";
  set.signals.push_back(signal(SignalType::kImitate, 1, 5.5, 1.0));
  set.signals.push_back(signal(SignalType::kGaze, 0, 10.0, 1.0));  // the next round's
  set.signals.push_back(signal(SignalType::kNod, 1, 1.0, 0.5));    // long before
  GuidanceOptions o = eased(0.2);
  o.imitation_cutoff = 400;
  RoundDirection d = signals_to_constraints(set, second_round(), o, "stand");
  EXPECT_EQ(d.state[0], 2);
  EXPECT_EQ(d.state[1], 0);
  EXPECT_FALSE(d.constraints[0].any());
  const RoundConstraints& c = d.constraints[1];
  EXPECT_EQ(c.imitate_from, 75);  // 0.5 s early, but not before the new frames
  EXPECT_EQ(c.imitate_to, 120);
  EXPECT_FALSE(c.trajectory());
  ASSERT_EQ(d.constraints_record.size(), 1u);
  EXPECT_EQ(d.constraints_record[0]["cutoff_t"], 400);
  EXPECT_EQ(d.signals.size(), 1u);
}

}  // namespace
}  // namespace sa
