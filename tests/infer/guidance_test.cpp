// The guidance operators on real clips of a store (no trained model needed): the gradient
// steps reduce each constraint's error, imitation copies the partner's upper body.
#include "infer/guidance.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "tests/infer/clip_fixture.h"

namespace sa {
namespace {

using Fixture = test::ClipFixture;

TEST(Guidance, GradientStepsReduceHeadAndRootErrors) {
  Fixture fx;
  InferConfig ic;
  Guidance g(fx.skeleton, fx.data->mean(), fx.data->std(), fx.forward, ic.guidance, ic.root,
             ic.post.join_frames, 30.0);
  EXPECT_EQ(fx.skeleton.names[g.head_joint()], "Head");
  auto x = fx.data->batch({0, 1}).motion;
  std::vector<RoundConstraints> cs(2);
  // A: look 30 degrees to the left of straight ahead (+X in the canonical frame).
  Eigen::Vector3d target(std::cos(M_PI / 6), 0, -std::sin(M_PI / 6));
  for (int f = 30; f < 90; ++f)
    cs[0].head_frames.push_back(f), cs[0].head_targets.push_back(target);
  cs[1].root = true, cs[1].root_frame = 149, cs[1].root_xz = Eigen::Vector2d(0.8, -0.3),
  cs[1].root_yaw = 0.4;
  auto head_error = [&](const at::Tensor& x0) {
    auto d = g.head_directions(x0)[0].slice(0, 30, 90);
    auto t = torch::tensor({float(target.x()), float(target.y()), float(target.z())});
    return (d - t).pow(2).sum(1).mean().item<double>();
  };
  const int J = fx.skeleton.size();
  auto root_error = [&](const at::Tensor& x0) {
    auto f = (x0 * fx.data->std() + fx.data->mean())[1][149];
    return std::hypot(f[3 * J].item<double>() - 0.8, f[3 * J + 2].item<double>() + 0.3);
  };
  double head0 = head_error(x), root0 = root_error(x);
  auto y = x;
  for (int i = 0; i < 10; ++i) y = g.apply_trajectory(y, cs);
  EXPECT_LT(head_error(y), 0.5 * head0) << head0;
  EXPECT_LT(root_error(y), 0.5 * root0) << root0;
  // Frames without constraints keep their values for the head's own rotation.
  EXPECT_TRUE(torch::allclose(y[0].slice(0, 0, 30), x[0].slice(0, 0, 30)));
}

// A gaze aims from where the output puts the head: on the root as infer.root_decode decodes
// it. A's displacement channel stands still while its absolute channel walks along +X (0.6-1.8 m
// on the gaze frames); decoded by velocity, A stays where it started, B 1.5 m to its left there.
TEST(Guidance, GradientGazeAimsFromTheDecodedRoot) {
  Fixture fx;
  InferConfig ic;
  ic.root.mode = RootDecode::kVelocity;
  Guidance g(fx.skeleton, fx.data->mean(), fx.data->std(), fx.forward, ic.guidance, ic.root,
             ic.post.join_frames, 30.0);
  const int J = fx.skeleton.size(), head = g.head_joint();
  auto feats = fx.data->batch({0, 1}).motion * fx.data->std() + fx.data->mean();
  feats[0].narrow(1, 3 * J + 3, 3).zero_();
  feats[0]
      .narrow(1, 3 * J, 1)
      .add_(torch::arange(feats.size(1)).to(torch::kFloat32).view({-1, 1}) * 0.02);
  auto x = (feats - fx.data->mean()) / fx.data->std();
  FkResult before = forward_kinematics(feats, fx.skeleton);
  const auto pos = test::joint_position;
  std::vector<RoundConstraints> cs(2);
  cs[0].partner_shift =
      pos(before, 0, 0, head) - pos(before, 1, 0, head) + Eigen::Vector3d(0, 0, -1.5);
  for (int f = 30; f < 90; ++f) cs[0].gaze_frames.push_back(f);
  // The mean horizontal angle on the gaze frames between A's head and B's, seen from A's head
  // on the decoded root (the frame-0 position held).
  auto miss = [&](const at::Tensor& x0) {
    FkResult fk = forward_kinematics(x0 * fx.data->std() + fx.data->mean(), fx.skeleton);
    auto dirs = g.head_directions(x0)[0];
    double sum = 0;
    for (int f = 30; f < 90; ++f) {
      const Eigen::Vector3d own = pos(fk, 0, f, head) - pos(fk, 0, f, 0) + pos(fk, 0, 0, 0);
      const Eigen::Vector3d to_b = pos(fk, 1, f, head) + cs[0].partner_shift - own;
      auto d = dirs[f];
      const double a =
          std::atan2(-d[2].item<double>(), d[0].item<double>()) - std::atan2(-to_b.z(), to_b.x());
      sum += std::abs(std::remainder(a, 2 * M_PI));
    }
    return sum / 60 * 180 / M_PI;
  };
  auto y = x;
  for (int i = 0; i < 10; ++i) y = g.apply_trajectory(y, cs);
  std::printf("gaze off the partner from the decoded root: %.3f deg before, %.3f after\n", miss(x),
              miss(y));
  // This machine: 35.4 deg before, 0.27 after one step, 0.000 after ten; aimed from the
  // absolute channel (as before stop 40), 49.6 after ten.
  EXPECT_LT(miss(y), 1.0);
}

TEST(Guidance, ImitationCopiesThePartnersUpperBodyOnItsFrames) {
  Fixture fx;
  Guidance g(fx.skeleton, fx.data->mean(), fx.data->std(), fx.forward, GuidanceOptions{},
             RootDecodeOptions{}, PostprocessOptions{}.join_frames, 30.0);
  auto x = fx.data->batch({0, 3}).motion;
  std::vector<RoundConstraints> cs(2);
  cs[1].imitate_from = 40, cs[1].imitate_to = 80;
  auto y = g.apply_imitation(x, cs);
  const int head = fx.skeleton.find("Head"), foot = fx.skeleton.find("LeftFoot");
  EXPECT_TRUE(torch::equal(y[1].slice(0, 40, 80).narrow(1, 3 * head, 3),
                           x[0].slice(0, 40, 80).narrow(1, 3 * head, 3)));
  EXPECT_TRUE(torch::equal(y[1].slice(0, 40, 80).narrow(1, 3 * foot, 3),
                           x[1].slice(0, 40, 80).narrow(1, 3 * foot, 3)));
  EXPECT_TRUE(torch::equal(y[1].slice(0, 0, 40), x[1].slice(0, 0, 40)));
  EXPECT_TRUE(torch::equal(y[0], x[0]));
}

}  // namespace
}  // namespace sa
