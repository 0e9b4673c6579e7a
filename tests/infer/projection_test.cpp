// Projection guidance on real clips of a store (no trained model needed): the head reaches its
// target with the turn shared along the spine, the root follows its trajectory in both of its
// channels, frames without constraints are untouched; the easing weights and the smoothing.
#include "infer/projection.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <functional>

#include "core/smoothing.h"
#include "data/dataset/synthetic.h"
#include "data/motion/fk_torch.h"
#include "infer/sampler.h"
#include "tests/infer/clip_fixture.h"

namespace sa {
namespace {

struct Fixture : test::ClipFixture {
  at::Tensor feats() { return data->batch({0, 1}).motion * data->std() + data->mean(); }
};

double yaw_of(const at::Tensor& v) {  // v [3]
  return std::atan2(-v[2].item<double>(), v[0].item<double>());
}

at::Tensor forward_t(const Eigen::Vector3d& f) {
  return torch::tensor({float(f.x()), float(f.y()), float(f.z())});
}

// The largest horizontal angle (degrees) on frames [from, to) between A's head's facing and
// the direction from A's head (as `own` places it) to B's head moved by `shift`.
double worst_gaze_miss(const FkResult& after, int head, const at::Tensor& fwd,
                       const Eigen::Vector3d& shift, int from, int to,
                       const std::function<Eigen::Vector3d(int)>& own) {
  double worst = 0;
  for (int f = from; f < to; ++f) {
    const Eigen::Vector3d to_b = test::joint_position(after, 1, f, head) + shift - own(f);
    auto d = torch::matmul(after.rotations[0][f][head], fwd);
    const double miss = yaw_of(d) - std::atan2(-to_b.z(), to_b.x());
    worst = std::max(worst, std::abs(std::remainder(miss, 2 * M_PI)));
  }
  return worst * 180 / M_PI;
}

// A gaze on frames [from, to), no easing.
void gaze_on(RoundConstraints& c, int from, int to) {
  c.gaze_from = from, c.gaze_to = to, c.gaze_ease = 0;
  for (int f = from; f < to; ++f) c.gaze_frames.push_back(f);
}

TEST(Projection, TurnSharesFollowTheChainsNeckByName) {
  // The synthetic rig's chain Spine, Spine1, Neck, Head: the spine joints split what the head
  // and the neck leave, the neck nods with the head. A rig whose joints are not named as a neck
  // (j1, j2, j3, head) reads the joint below the head as one.
  InferConfig ic;
  const Skeleton syn = synthetic_skeleton();
  Projection p(syn, syn.find("Head"), Eigen::Vector3d::UnitZ(), ic.guidance, ic.root,
               ic.post.join_frames, 30.0);
  ASSERT_EQ(p.chain().size(), 4u);
  EXPECT_EQ(syn.names[p.chain()[2]], "Neck");
  const double rest = 1 - ic.guidance.head_turn_share - ic.guidance.neck_turn_share;
  const std::vector<double> yaw = {rest / 2, rest / 2, ic.guidance.neck_turn_share,
                                   ic.guidance.head_turn_share},
                            pitch = {0, 0, 0.4, 0.6};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.yaw_shares()[i], yaw[i], 1e-12) << i;
    EXPECT_NEAR(p.pitch_shares()[i], pitch[i], 1e-12) << i;
  }
  Skeleton plain = syn;
  for (int i = 0; i < 3; ++i) plain.names[p.chain()[i]] = "j" + std::to_string(i + 1);
  Projection q(plain, plain.find("Head"), Eigen::Vector3d::UnitZ(), ic.guidance, ic.root,
               ic.post.join_frames, 30.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(q.yaw_shares()[i], yaw[i], 1e-12) << i;
    EXPECT_NEAR(q.pitch_shares()[i], pitch[i], 1e-12) << i;
  }
}

TEST(Projection, GazeTurnReachesTheTargetSharedAlongTheChain) {
  Fixture fx;
  InferConfig ic;
  ic.guidance.gaze_tolerance_deg = 0;  // the target itself
  const int head = fx.skeleton.find("Head");
  Projection proj(fx.skeleton, head, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0);
  // The chain from the root's child to the head, its yaw shares summing to 1.
  ASSERT_GE(proj.chain().size(), 2u);
  EXPECT_EQ(proj.chain().back(), head);
  double sum = 0;
  for (double s : proj.yaw_shares()) sum += s;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // This skeleton's chain is Spine, Head, no neck: the head takes the neck's share too (its
  // rotation carries the neck's), the spine the rest; a nod is the head's alone.
  ASSERT_EQ(proj.chain().size(), 2u);
  EXPECT_NEAR(proj.yaw_shares().back(), ic.guidance.head_turn_share + ic.guidance.neck_turn_share,
              1e-12);
  EXPECT_NEAR(proj.yaw_shares().front(),
              1 - ic.guidance.head_turn_share - ic.guidance.neck_turn_share, 1e-12);
  EXPECT_NEAR(proj.pitch_shares().back(), 1.0, 1e-12);
  EXPECT_NEAR(proj.pitch_shares().front(), 0.0, 1e-12);

  auto x = fx.feats();
  auto fwd = forward_t(fx.forward);
  FkResult before = forward_kinematics(x, fx.skeleton);
  auto turn = [&](const FkResult& fk, int j, int f) {
    return yaw_of(torch::matmul(fk.rotations[0][f][j], fwd));
  };
  std::vector<RoundConstraints> cs(2);
  // A looks at B, whose head is put 100 m away, level, 90 degrees to the right of where A's head
  // faces at frame 60 (from A's head, B's is then in that direction within 0.6 degrees), on
  // frames 30-89.
  const double want = turn(before, head, 60) - M_PI / 2;
  cs[0].partner_shift = test::joint_position(before, 0, 60, head) -
                        test::joint_position(before, 1, 60, head) +
                        100 * Eigen::Vector3d(std::cos(want), 0, -std::sin(want));
  gaze_on(cs[0], 30, 90);
  auto y = proj.apply(x, cs);
  FkResult after = forward_kinematics(y, fx.skeleton);
  double worst = 0, elevation = 0;
  for (int f = 30; f < 90; ++f) {
    auto d = torch::matmul(after.rotations[0][f][head], fwd);
    auto d0 = torch::matmul(before.rotations[0][f][head], fwd);
    worst = std::max(worst, std::abs(std::remainder(yaw_of(d) - want, 2 * M_PI)));
    elevation = std::max(
        elevation, std::abs(std::asin(d[1].item<double>()) - std::asin(d0[1].item<double>())));
  }
  // The smooth part of the head's heading is the target; what is left is the clip's own
  // frame-to-frame motion (a few degrees at most on this capture). The elevation is the clip's.
  EXPECT_LT(worst * 180 / M_PI, 4.0);
  EXPECT_LT(elevation * 180 / M_PI, 0.05);
  // The turn is split as people make one: up to about head_turn_max_deg by the upper body
  // (max tanh(turn / max)), shared along the chain, the rest by the whole body (the root).
  const int spine = proj.chain().front();
  auto change = [&](int j) {
    return std::remainder(turn(after, j, 60) - turn(before, j, 60), 2 * M_PI);
  };
  const double total = change(head), max = ic.guidance.head_turn_max_deg * M_PI / 180;
  const double upper = max * std::tanh(total / max);
  EXPECT_NEAR(std::abs(total), M_PI / 2, 0.1);
  EXPECT_NEAR(change(0), total - upper, 0.02) << total;
  EXPECT_NEAR(change(spine) - change(0), proj.yaw_shares().front() * upper, 0.02);
  // Untouched: the frames before the gaze, and person B. After the gaze the body stays turned
  // (the root's turn at the gaze's last frame, held) and the rest of the pose is the clip's.
  EXPECT_TRUE(torch::equal(y[0].slice(0, 0, 30), x[0].slice(0, 0, 30)));
  EXPECT_TRUE(torch::equal(y[1], x[1]));
  const int K = static_cast<int>(x.size(1));
  const double held = std::remainder(turn(after, 0, 89) - turn(before, 0, 89), 2 * M_PI);
  for (int f = 90; f < K; f += 20) {
    EXPECT_NEAR(std::remainder(turn(after, 0, f) - turn(before, 0, f), 2 * M_PI), held, 1e-3) << f;
    EXPECT_TRUE(torch::allclose(y[0][f].slice(0, 3), x[0][f].slice(0, 3))) << f;
  }
}

TEST(Projection, NeutralHeadAxisIsTheRestForwardSeenFromTheMeanHead) {
  // Known answer: the synthetic rig, every mean rotation zero but Spine's (0, 0.1, 0) and the
  // Head's (0.2, 0, 0): the axis is (R_spine R_head)^T forward.
  const Skeleton syn = synthetic_skeleton();
  const int head = syn.find("Head"), spine = syn.find("Spine");
  std::vector<float> mean(3 * syn.size() + 6, 0.0f);
  mean[3 * spine + 1] = 0.1f, mean[3 * head] = 0.2f;
  const Eigen::Vector3d f(0, 0, 1);
  const Eigen::Matrix3d chain =
      Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d want = chain.transpose() * f;
  EXPECT_LT((neutral_head_axis(syn, head, mean, f) - want).norm(), 1e-6);
  // Too short a mean, or no head: the forward itself.
  EXPECT_LT((neutral_head_axis(syn, head, {}, f) - f).norm(), 1e-12);

  // A rig whose head is tilted 8 degrees down in its data (as the PyMO walk rig's is under a
  // retargeted corpus), nodding 3 degrees about it while the body turns all the way round: the
  // mean pose's axis reads the heads as level, the rest forward as 8 degrees down.
  const int K = 240, D = 3 * syn.size() + 6;
  at::Tensor feats = torch::zeros({1, K, D});
  for (int k = 0; k < K; ++k) {
    const double yaw = 2 * M_PI * k / K, nod = 3 * M_PI / 180 * std::sin(0.4 * k);
    feats[0][k][1] = yaw;                          // the root, about the vertical
    feats[0][k][3 * head] = 8 * M_PI / 180 + nod;  // about +X: the +Z forward tips down
    feats[0][k][3 * syn.size() + 1] = 0.9;         // the root's height
  }
  const at::Tensor m = feats[0].mean(0).contiguous();
  const Eigen::Vector3d axis = neutral_head_axis(
      syn, head, std::vector<float>(m.data_ptr<float>(), m.data_ptr<float>() + m.numel()), f);
  FkResult fk = forward_kinematics(feats, syn);
  auto mean_elevation = [&](const Eigen::Vector3d& a) {
    auto d = torch::matmul(fk.rotations.select(2, head), forward_t(a));  // [1, K, 3]
    return torch::asin(d.select(2, 1).clamp(-1, 1)).mean().item<double>() * 180 / M_PI;
  };
  EXPECT_NEAR(mean_elevation(f), -8.0, 0.3);
  EXPECT_NEAR(mean_elevation(axis), 0.0, 0.3);

  // A gaze steers the axis's heading and leaves its elevation as the clip had it (a gaze sets
  // where the head points on the floor; the pitch, its nods, stay the model's).
  Fixture fx;
  const int h = fx.skeleton.find("Head");
  InferConfig ic;
  ic.guidance.gaze_tolerance_deg = 0;
  const Eigen::Vector3d tilted =
      Eigen::AngleAxisd(-10 * M_PI / 180, fx.forward.cross(Eigen::Vector3d::UnitY()).normalized()) *
      fx.forward;  // 10 degrees below the forward
  ASSERT_LT(tilted.y(), 0);
  Projection proj(fx.skeleton, h, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0,
                  tilted);
  auto x = fx.feats();
  FkResult before = forward_kinematics(x, fx.skeleton);
  std::vector<RoundConstraints> cs(2);
  const Eigen::Vector3d a60 = test::joint_position(before, 0, 60, h),
                        b60 = test::joint_position(before, 1, 60, h);
  cs[0].partner_shift = a60 - b60 + Eigen::Vector3d(0, 0, 100);  // B's head 100 m ahead, level
  gaze_on(cs[0], 30, 90);
  FkResult after = forward_kinematics(proj.apply(x, cs), fx.skeleton);
  auto axis_at = [&](const FkResult& fk, const Eigen::Vector3d& a, int f) {
    return torch::matmul(fk.rotations[0][f][h], forward_t(a));
  };
  auto elevation = [](const at::Tensor& d) { return std::asin(d[1].item<double>()) * 180 / M_PI; };
  for (int f = 30; f < 90; f += 10) {
    EXPECT_NEAR(elevation(axis_at(after, tilted, f)), elevation(axis_at(before, tilted, f)), 0.05)
        << f;
    // B straight ahead along +Z: a heading of -90 degrees (0 = +X, as yaw_of).
    EXPECT_LT(std::abs(yaw_of(axis_at(after, tilted, f)) + M_PI / 2) * 180 / M_PI, 4.0) << f;
  }
}

// The heading on frames 55-65 after a gaze at a target `off_deg` to the right of the head's
// heading at frame 60 (B's head 100 m away): the mean miss in degrees.
double mean_miss_after_gaze(double off_deg, const InferConfig& ic) {
  Fixture fx;
  const int head = fx.skeleton.find("Head");
  Projection proj(fx.skeleton, head, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0);
  auto x = fx.feats();
  auto fwd = forward_t(fx.forward);
  FkResult before = forward_kinematics(x, fx.skeleton);
  const double want =
      yaw_of(torch::matmul(before.rotations[0][60][head], fwd)) - off_deg * M_PI / 180;
  std::vector<RoundConstraints> cs(2);
  cs[0].partner_shift = test::joint_position(before, 0, 60, head) -
                        test::joint_position(before, 1, 60, head) +
                        100 * Eigen::Vector3d(std::cos(want), 0, -std::sin(want));
  gaze_on(cs[0], 30, 90);
  FkResult after = forward_kinematics(proj.apply(x, cs), fx.skeleton);
  double sum = 0;
  for (int f = 55; f <= 65; ++f)
    sum += std::abs(
        std::remainder(yaw_of(torch::matmul(after.rotations[0][f][head], fwd)) - want, 2 * M_PI));
  return sum / 11 * 180 / M_PI;
}

TEST(Projection, GazeWithinItsToleranceKeepsTheModelsHeading) {
  // infer.gaze_tolerance_deg 10: a partner 5 degrees off is left where the model looks (the
  // soft dead band moves the heading by 5 - 10 tanh(0.5) = 0.4 degrees), one 40 degrees off
  // is brought to the band's edge, 10 degrees off; without a tolerance both are met.
  InferConfig ic;
  ASSERT_EQ(ic.guidance.gaze_tolerance_deg, 10.0);
  EXPECT_NEAR(mean_miss_after_gaze(5, ic), 5.0, 1.5);
  EXPECT_NEAR(mean_miss_after_gaze(40, ic), 10.0, 2.5);
  ic.guidance.gaze_tolerance_deg = 0;
  EXPECT_LT(mean_miss_after_gaze(5, ic), 1.5);
  EXPECT_LT(mean_miss_after_gaze(40, ic), 2.5);
}

TEST(Projection, ANodAddsToTheHeadsOwnPitchAtTheLastStepOnly) {
  // A nod on frames 30-59 during a gaze: the head's elevation is the clip's plus the nod's
  // curve, frame by frame; without the nods (a guided step before the last) the pitch is the
  // clip's alone.
  Fixture fx;
  InferConfig ic;
  const int head = fx.skeleton.find("Head");
  Projection proj(fx.skeleton, head, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0);
  auto x = fx.feats();
  auto fwd = forward_t(fx.forward);
  FkResult before = forward_kinematics(x, fx.skeleton);
  std::vector<RoundConstraints> cs(2);
  cs[0].partner_shift = Eigen::Vector3d(0, 0, 100);
  gaze_on(cs[0], 20, 90);
  for (int f = 30; f < 60; ++f) {
    cs[0].head_frames.push_back(f);
    cs[0].head_targets.emplace_back(1, 0, 0);
    cs[0].nod_pitch.push_back(nod_pitch(f - 30, 30, 30.0, ic.guidance.nod_deg, ic.guidance.nod_hz));
  }
  auto elevation = [&](const FkResult& fk, int f) {
    auto d = torch::matmul(fk.rotations[0][f][head], fwd);
    return std::asin(d[1].item<double>());
  };
  FkResult nodded = forward_kinematics(proj.apply(x, cs, 0, true), fx.skeleton);
  FkResult plain = forward_kinematics(proj.apply(x, cs, 0, false), fx.skeleton);
  double largest = 0;
  for (int f = 20; f < 90; ++f) {
    const double add = f >= 30 && f < 60 ? cs[0].nod_pitch[f - 30] : 0.0;
    largest = std::max(largest, std::abs(add));
    EXPECT_NEAR(elevation(nodded, f), elevation(before, f) + add, 1e-3) << f;
    EXPECT_NEAR(elevation(plain, f), elevation(before, f), 1e-3) << f;
  }
  EXPECT_GT(largest * 180 / M_PI, 0.8 * ic.guidance.nod_deg);
}

// A partner close behind: the body's turn swings the head about the hips, so a target taken
// from where the head was before the turn misses. The edit aims from the turned heads.
TEST(Projection, GazeAimsFromTheTurnedHead) {
  Fixture fx;
  InferConfig ic;
  ic.guidance.gaze_tolerance_deg = 0;  // the target itself
  const int head = fx.skeleton.find("Head");
  Projection proj(fx.skeleton, head, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0);
  auto x = fx.feats();
  auto fwd = forward_t(fx.forward);
  FkResult before = forward_kinematics(x, fx.skeleton);
  // B's head 0.7 m from A's, level, 150 degrees to the right of where A's head faces at
  // frame 60, on frames 30-89: the turn is mostly the body's.
  const double want = yaw_of(torch::matmul(before.rotations[0][60][head], fwd)) - 150 * M_PI / 180;
  std::vector<RoundConstraints> cs(2);
  cs[0].partner_shift = test::joint_position(before, 0, 60, head) -
                        test::joint_position(before, 1, 60, head) +
                        0.7 * Eigen::Vector3d(std::cos(want), 0, -std::sin(want));
  gaze_on(cs[0], 30, 90);
  auto y = proj.apply(x, cs);
  FkResult after = forward_kinematics(y, fx.skeleton);
  const double worst = worst_gaze_miss(after, head, fwd, cs[0].partner_shift, 30, 90, [&](int f) {
    return test::joint_position(after, 0, f, head);
  });
  double swing = 0;
  for (int f = 30; f < 90; ++f)
    swing = std::max(
        swing, (test::joint_position(after, 0, f, head) - test::joint_position(before, 0, f, head))
                   .norm());
  std::printf("the head swung by up to %.3f m; gaze off the partner by at most %.2f deg\n", swing,
              worst);
  EXPECT_GT(swing, 0.05);  // the case this is about: the turn moves the head
  // The clip's own frame-to-frame motion is what is left, as in the test above.
  EXPECT_LT(worst, 4.0);
}

// The heads are where the output puts them: the root as infer.root_decode decodes it. Here
// the displacement channel says A stands still while the absolute channel walks; decoded by
// velocity, A's gaze reaches B from where A stands.
TEST(Projection, GazeAimsFromTheDecodedRoot) {
  Fixture fx;
  InferConfig ic;
  ic.guidance.gaze_tolerance_deg = 0;  // the target itself
  ic.root.mode = RootDecode::kVelocity;
  const int head = fx.skeleton.find("Head"), J = fx.skeleton.size();
  Projection proj(fx.skeleton, head, fx.forward, ic.guidance, ic.root, ic.post.join_frames, 30.0);
  auto x = fx.feats();
  x[0].narrow(1, 3 * J + 3, 3).zero_();  // A's displacement: none
  x[0].narrow(1, 3 * J, 1).add_(torch::arange(x.size(1)).to(torch::kFloat32).view({-1, 1}) * 0.02);
  auto fwd = forward_t(fx.forward);
  FkResult before = forward_kinematics(x, fx.skeleton);
  // B's head 1.5 m to the left of A's at frame 0, level; gaze on frames 30-89 (A's absolute
  // channel has walked 0.6-1.8 m along +X by then).
  std::vector<RoundConstraints> cs(2);
  cs[0].partner_shift = test::joint_position(before, 0, 0, head) -
                        test::joint_position(before, 1, 0, head) + Eigen::Vector3d(0, 0, -1.5);
  gaze_on(cs[0], 30, 90);
  auto y = proj.apply(x, cs);
  FkResult after = forward_kinematics(y, fx.skeleton);
  // A's root decoded: the frame-0 position held.
  const Eigen::Vector3d still = test::joint_position(after, 0, 0, 0);
  const double worst = worst_gaze_miss(after, head, fwd, cs[0].partner_shift, 30, 90, [&](int f) {
    return Eigen::Vector3d(test::joint_position(after, 0, f, head) -
                           test::joint_position(after, 0, f, 0) + still);
  });
  std::printf("gaze off the partner, seen from the decoded root: at most %.2f deg\n", worst);
  EXPECT_LT(worst, 4.0);
}

TEST(Projection, RootFollowsItsTrajectoryInBothChannels) {
  Fixture fx;
  InferConfig ic;
  Projection proj(fx.skeleton, fx.skeleton.find("Head"), fx.forward, ic.guidance, ic.root,
                  ic.post.join_frames, 30.0);
  auto x = fx.feats();
  const int J = fx.skeleton.size(), K = static_cast<int>(x.size(1));
  std::vector<RoundConstraints> cs(2);
  RoundConstraints& c = cs[1];
  c.root = true, c.root_from = 20, c.root_frame = K - 1;
  c.root_start =
      Eigen::Vector2d(x[1][20][3 * J].item<double>(), x[1][20][3 * J + 2].item<double>());
  c.root_xz = c.root_start + Eigen::Vector2d(0.8, -0.3);
  c.root_yaw = 0.5;
  auto y = proj.apply(x, cs);
  const double ex = y[1][K - 1][3 * J].item<double>() - c.root_xz.x(),
               ez = y[1][K - 1][3 * J + 2].item<double>() - c.root_xz.y();
  EXPECT_LT(std::hypot(ex, ez), 0.02);
  auto fk = forward_kinematics(y, fx.skeleton);
  const double facing = yaw_of(torch::matmul(fk.rotations[1][K - 1][0], forward_t(fx.forward)));
  EXPECT_LT(std::abs(std::remainder(facing - 0.5, 2 * M_PI)) * 180 / M_PI, 3.0);
  // The displacement channel carries the same edit as the position channel.
  auto dpos = (y[1] - x[1]).narrow(1, 3 * J, 3), ddisp = (y[1] - x[1]).narrow(1, 3 * J + 3, 3);
  auto integrated = ddisp.cumsum(0);
  EXPECT_LT((integrated - dpos).abs().max().item<double>(), 1e-4);
  EXPECT_TRUE(torch::equal(y[1].slice(0, 0, 20), x[1].slice(0, 0, 20)));
  EXPECT_TRUE(torch::equal(y[0], x[0]));
}

// A move given to a walking person keeps their speed across the round's first new frame: the
// correction toward the target starts at zero in value and slope (a path from the last known
// position to the target instead stalled the first new frame on the last known one).
TEST(Projection, AMoveLeavesTheKnownFramesAtTheirVelocity) {
  Fixture fx;
  InferConfig ic;
  Projection proj(fx.skeleton, fx.skeleton.find("Head"), fx.forward, ic.guidance, ic.root,
                  ic.post.join_frames, 30.0);
  auto x = fx.feats();
  const int J = fx.skeleton.size(), K = static_cast<int>(x.size(1)), from = 20;
  const double v = 0.04;  // m a frame along +x: 1.2 m/s
  for (int k = 0; k < K; ++k) {
    x[1][k][3 * J] = v * k;
    x[1][k][3 * J + 2] = 0.0;
    x[1][k][3 * J + 3] = k ? v : 0.0;
    x[1][k][3 * J + 5] = 0.0;
  }
  std::vector<RoundConstraints> cs(2);
  RoundConstraints& c = cs[1];
  c.root = true, c.root_from = from, c.root_frame = K - 1;
  c.root_start = Eigen::Vector2d(v * (from - 1), 0);  // the last known frame, as generate gives
  c.root_xz = Eigen::Vector2d(v * (K - 1) + 0.3, 0.2);
  auto y = proj.apply(x, cs);
  auto root_x = [&](int k) { return y[1][k][3 * J].item<double>(); };
  // The target is reached, and the speed across the join is the walk's.
  EXPECT_NEAR(root_x(K - 1), c.root_xz.x(), 0.02);
  EXPECT_NEAR(y[1][K - 1][3 * J + 2].item<double>(), 0.2, 0.02);
  for (int k = from; k <= from + 1; ++k) EXPECT_NEAR(root_x(k) - root_x(k - 1), v, 0.1 * v) << k;
  EXPECT_NEAR(y[1][from][3 * J + 3].item<double>(), v, 0.1 * v);
  // The correction's acceleration at the join is a small part of the speed (smoothstep, 130
  // frames: 6 * 0.36 m / 130^2 at most).
  EXPECT_LT(std::abs(root_x(from + 1) - 2 * root_x(from) + root_x(from - 1)), 2e-4);
}

TEST(Projection, ConstraintWeightsEaseInAndOut) {
  EXPECT_DOUBLE_EQ(constraint_weight(9, 10, 20, 0), 0.0);
  EXPECT_DOUBLE_EQ(constraint_weight(10, 10, 20, 0), 1.0);
  EXPECT_DOUBLE_EQ(constraint_weight(20, 10, 20, 0), 0.0);
  // ease 4: smoothstep(1/4) = 0.15625 at the first frame, 1 from the fourth, down after the end.
  EXPECT_DOUBLE_EQ(constraint_weight(10, 10, 20, 4), 0.15625);
  EXPECT_DOUBLE_EQ(constraint_weight(13, 10, 20, 4), 1.0);
  EXPECT_DOUBLE_EQ(constraint_weight(19, 10, 20, 4), 1.0);
  EXPECT_DOUBLE_EQ(constraint_weight(20, 10, 20, 4), 1 - 0.15625);
  EXPECT_DOUBLE_EQ(constraint_weight(23, 10, 20, 4), 0.0);
  EXPECT_DOUBLE_EQ(constraint_weight(24, 10, 20, 4), 0.0);
  EXPECT_DOUBLE_EQ(constraint_weight(9, 10, 20, 4), 0.0);
}

TEST(Projection, GaussianSmoothingKeepsConstantsAndMass) {
  std::vector<double> c(20, 2.5), impulse(41, 0.0);
  for (double v : gaussian_smooth(c, 3.0)) EXPECT_NEAR(v, 2.5, 1e-12);
  impulse[20] = 1;
  auto s = gaussian_smooth(impulse, 2.0);
  double total = 0;
  for (double v : s) total += v;
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_NEAR(s[20], 1 / (std::sqrt(2 * M_PI) * 2.0), 2e-3);  // the Gaussian's peak
  EXPECT_EQ(gaussian_smooth(impulse, 0.0), impulse);
}

}  // namespace
}  // namespace sa
