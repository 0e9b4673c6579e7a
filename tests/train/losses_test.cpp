// Known answers for the auxiliary losses, the learning-rate schedule and the normalisation.
#include "train/losses.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "data/motion/features.h"
#include "data/motion/ground.h"
#include "data/motion/joint_sets.h"
#include "data/motion/motion_ops.h"
#include "tests/data/motion/motion_fixtures.h"
#include "train/lr_schedule.h"
#include "train/normalisation.h"

namespace sa {
namespace {

// A real motion's features [1, K, D] normalised with mean 0, std 1 (metres as they are).
struct Fixture {
  AuxLossContext ctx;
  at::Tensor x0;
  Fixture() {
    Motion m = test::make_motion("ZXY", 40, 30);
    scale_motion(m, 0.01);
    FeatureMatrix f = motion_to_features(m);
    const int64_t K = f.rows(), D = f.cols();
    x0 = torch::from_blob(f.data(), {1, K, D}, torch::kFloat32).clone();
    ctx.skeleton = m.skeleton;
    ctx.mean = torch::zeros({D});
    ctx.std = torch::ones({D});
    JointSets js = joint_sets(m.skeleton);
    ctx.foot[0] = js.foot[0], ctx.foot[1] = js.foot[1];
  }
};

TEST(AuxLosses, ZeroForTheDataItselfAndKnownForKnownErrors) {
  Fixture fx;
  TrainConfig w;
  w.loss_velocity = w.loss_fk = w.loss_root_consistency = 1;
  AuxLosses same = aux_losses(fx.x0, fx.x0, fx.ctx, w);
  EXPECT_NEAR(same.values.at("velocity"), 0, 1e-12);
  EXPECT_NEAR(same.values.at("fk"), 0, 1e-12);
  // The data's displacement channel is its position's frame difference.
  EXPECT_NEAR(same.values.at("root_consistency"), 0, 1e-10);
  // Every root position 0.1 m higher: the joints all move 0.1 m (FK MSE = 0.01 / 3 per
  // coordinate), frame differences do not change.
  const int64_t J = fx.ctx.skeleton.size();
  auto shifted = fx.x0.clone();
  shifted.select(2, 3 * J + 1).add_(0.1);
  AuxLosses up = aux_losses(shifted, fx.x0, fx.ctx, w);
  EXPECT_NEAR(up.values.at("fk"), 0.01 / 3, 1e-6);
  EXPECT_NEAR(up.values.at("velocity"), 0, 1e-12);
  EXPECT_NEAR(up.values.at("root_consistency"), 0, 1e-10);
  // Displacement channel off by 0.02 m in x on every frame: root consistency 0.02^2 / 3.
  auto slid = fx.x0.clone();
  slid.select(2, 3 * J + 3).add_(0.02);
  EXPECT_NEAR(aux_losses(slid, fx.x0, fx.ctx, w).values.at("root_consistency"), 0.0004 / 3, 1e-8);
  // The weighted total is the weighted sum, and it has a gradient.
  auto x = shifted.clone().requires_grad_(true);
  TrainConfig w2;
  w2.loss_fk = 10;
  AuxLosses g = aux_losses(x, fx.x0, fx.ctx, w2);
  EXPECT_NEAR(g.total.item<double>(), 10 * g.values.at("fk"), 1e-9);
  g.total.backward();
  EXPECT_GT(x.grad().abs().sum().item<double>(), 0);
  EXPECT_FALSE(any_aux_loss(TrainConfig{}));
}

TEST(AuxLosses, AccelerationTermsSeeJitterThatVelocityBarelyDoes) {
  Fixture fx;
  const int64_t K = fx.x0.size(1), D = fx.x0.size(2), J = fx.ctx.skeleton.size();
  TrainConfig w;
  w.loss_acceleration = w.loss_fk_acceleration = w.loss_velocity = 1;
  AuxLosses same = aux_losses(fx.x0, fx.x0, fx.ctx, w);
  EXPECT_NEAR(same.values.at("acceleration"), 0, 1e-12);
  EXPECT_NEAR(same.values.at("fk_acceleration"), 0, 1e-9);
  // A frame-to-frame jitter of +-e on one channel: first differences +-2e, second +-4e, so the
  // acceleration term is 16 e^2 / D (the MSE over every channel) and the velocity term 4 e^2 / D.
  const double e = 0.01;
  auto sign = 1 - 2 * (torch::arange(K, torch::kLong) % 2).to(torch::kFloat32);  // +1, -1, ...
  auto jitter = fx.x0.clone();
  jitter.select(2, 0).add_(sign.unsqueeze(0) * e);
  AuxLosses j = aux_losses(jitter, fx.x0, fx.ctx, w);
  EXPECT_NEAR(j.values.at("acceleration"), 16 * e * e / D, 1e-9);
  EXPECT_NEAR(j.values.at("velocity"), 4 * e * e / D, 1e-9);
  // The root 1 mm up and down every other frame: each joint's height jitters by +-1 mm, its
  // acceleration by +-4 mm x 30^2 = 3.6 m/s^2 in y alone: MSE 3.6^2 / 3 over the coordinates.
  auto bob = fx.x0.clone();
  bob.select(2, 3 * J + 1).add_(sign.unsqueeze(0) * 0.001);
  EXPECT_NEAR(aux_losses(bob, fx.x0, fx.ctx, w).values.at("fk_acceleration"), 3.6 * 3.6 / 3, 1e-3);
  // A constant velocity added to the root (a uniform glide) has no acceleration.
  auto glide = fx.x0.clone();
  glide.select(2, 3 * J).add_(torch::arange(K, torch::kFloat32).unsqueeze(0) * 0.01);
  EXPECT_NEAR(aux_losses(glide, fx.x0, fx.ctx, w).values.at("fk_acceleration"), 0, 1e-6);
  EXPECT_TRUE(any_aux_loss([] {
    TrainConfig t;
    t.loss_fk_acceleration = 1;
    return t;
  }()));
}

TEST(AuxLosses, AccelerationTermsOnlyAtLowNoiseWhenAsked) {
  // Two samples, the data twice; sample 0 drawn at t = 10, sample 1 at t = 500. The same
  // jitter as above on one channel of one sample: 16 e^2 / D over that sample's elements.
  Fixture fx;
  const int64_t K = fx.x0.size(1), D = fx.x0.size(2), J = fx.ctx.skeleton.size();
  const auto x0 = torch::cat({fx.x0, fx.x0});
  const auto t = torch::tensor({int64_t{10}, int64_t{500}});
  const double e = 0.01;
  auto sign = 1 - 2 * (torch::arange(K, torch::kLong) % 2).to(torch::kFloat32);
  auto jittered = [&](int64_t sample, int64_t channel, double size) {
    auto q = x0.clone();
    q.select(0, sample).select(1, channel).add_(sign * size);
    return q;
  };
  TrainConfig w;
  w.loss_acceleration = w.loss_fk_acceleration = 1;
  w.loss_acceleration_max_t = 100;
  // The jitter on the high-noise sample is not counted; on the low-noise one it is, as the
  // mean over that sample's elements alone.
  AuxLosses high = aux_losses(jittered(1, 0, e), x0, fx.ctx, w, t);
  EXPECT_NEAR(high.values.at("acceleration"), 0, 1e-12);
  AuxLosses low = aux_losses(jittered(0, 0, e), x0, fx.ctx, w, t);
  EXPECT_NEAR(low.values.at("acceleration"), 16 * e * e / D, 1e-9);
  // The root's 1-mm bob (3.6 m/s^2 in y, as above) on the low-noise sample: 3.6^2 / 3.
  EXPECT_NEAR(
      aux_losses(jittered(0, 3 * J + 1, 0.001), x0, fx.ctx, w, t).values.at("fk_acceleration"),
      3.6 * 3.6 / 3, 1e-3);
  EXPECT_NEAR(
      aux_losses(jittered(1, 3 * J + 1, 0.001), x0, fx.ctx, w, t).values.at("fk_acceleration"), 0,
      1e-9);
  // Without the limit, or without t, both samples count: the mean over both halves it.
  TrainConfig every = w;
  every.loss_acceleration_max_t = 0;
  EXPECT_NEAR(aux_losses(jittered(1, 0, e), x0, fx.ctx, every, t).values.at("acceleration"),
              8 * e * e / D, 1e-9);
  EXPECT_NEAR(aux_losses(jittered(1, 0, e), x0, fx.ctx, w).values.at("acceleration"), 8 * e * e / D,
              1e-9);
  // No sample under the limit: the terms are 0, not NaN.
  w.loss_acceleration_max_t = 5;
  AuxLosses none = aux_losses(jittered(0, 0, e), x0, fx.ctx, w, t);
  EXPECT_EQ(none.values.at("acceleration"), 0);
  EXPECT_EQ(none.total.item<double>(), 0);
}

TEST(AuxLosses, FootLossCountsOnlyContactFrames) {
  Fixture fx;
  const int64_t K = fx.x0.size(1), J = fx.ctx.skeleton.size();
  // The data stands still (root and rotations frozen at frame 0): both feet in contact on
  // every frame. A prediction sliding 0.01 m per frame in x skates at 0.3 m/s: loss 0.09.
  auto still = fx.x0.narrow(1, 0, 1).expand({1, K, fx.x0.size(2)}).clone();
  still.narrow(2, 3 * J + 3, 3).zero_();
  auto slide = still.clone();
  slide.select(2, 3 * J) += torch::arange(K, torch::kFloat32) * 0.01;
  TrainConfig w;
  w.loss_foot = 1;
  EXPECT_NEAR(aux_losses(slide, still, fx.ctx, w).values.at("foot"), 0.09, 1e-5);
  EXPECT_NEAR(aux_losses(still, still, fx.ctx, w).values.at("foot"), 0, 1e-10);
  // Without contact frames (a zero speed threshold) sliding costs nothing.
  AuxLossContext none = fx.ctx;
  none.contact_speed_mps = 0;
  EXPECT_NEAR(aux_losses(slide, still, none, w).values.at("foot"), 0, 1e-10);
}

// Every foot point's world height per frame [frames][points], through the Motion's own forward
// kinematics (not the loss's): the joints `points` and then their End Sites.
std::vector<std::vector<double>> foot_heights(const Motion& m, const std::vector<int>& points) {
  const int J = m.skeleton.size();
  const auto pos = world_positions(m);
  const auto rot = world_rotations(m);
  std::vector<std::vector<double>> out(m.frames);
  for (int f = 0; f < m.frames; ++f) {
    for (int j : points) out[f].push_back(pos[size_t(f) * J + j].y());
    for (int j : points)
      if (m.skeleton.end_sites[j])
        out[f].push_back(
            (pos[size_t(f) * J + j] + rot[size_t(f) * J + j] * *m.skeleton.end_sites[j]).y());
  }
  return out;
}

// loss_floor: the foot points' squared sinking under the floor (y = 0), or under the data's own
// point where that is lower, over every point and frame; 0 for the data itself.
TEST(AuxLosses, FloorLossIsTheFootPointsSinking) {
  Motion m = test::make_motion("ZXY", 40, 30);
  scale_motion(m, 0.01);
  const JointSets js = joint_sets(m.skeleton);
  const std::vector<int> feet{js.foot[0], js.foot[1]};
  AuxLossContext ctx;
  ctx.skeleton = m.skeleton;
  set_foot_points(ctx, feet);
  ASSERT_FALSE(ctx.foot_ends.empty());  // the fixture's toes end in End Sites
  // The data raised or lowered so that its lowest foot point over the clip is at `lowest`.
  auto placed = [&](double lowest) {
    Motion p = m;
    double low = 1e9;
    for (double y : lowest_foot_points(m, feet)) low = std::min(low, y);
    for (auto& r : p.root_positions) r.y() += lowest - low;
    return p;
  };
  auto features = [](const Motion& p) {
    FeatureMatrix f = motion_to_features(p);
    return torch::from_blob(f.data(), {1, f.rows(), f.cols()}, torch::kFloat32).clone();
  };
  auto expected = [&](const Motion& data, double drop) {
    double sum = 0;
    int n = 0;
    for (const auto& frame : foot_heights(data, ctx.foot_points))
      for (double y : frame) {
        const double sink = std::max(0.0, std::min(y, 0.0) - (y - drop));
        sum += sink * sink, ++n;
      }
    return sum / n;
  };
  const int64_t D = features(m).size(2), J = m.skeleton.size();
  ctx.mean = torch::zeros({D}), ctx.std = torch::ones({D});
  TrainConfig w;
  w.loss_floor = 1;
  for (double lowest : {0.05, -0.03}) {  // the data above the floor, then its toes under it
    const Motion data = placed(lowest);
    const at::Tensor x0 = features(data);
    EXPECT_NEAR(aux_losses(x0, x0, ctx, w).values.at("floor"), 0, 1e-12);
    for (double drop : {0.02, 0.1}) {
      at::Tensor low = x0.clone();
      low.select(2, 3 * J + 1).sub_(drop);  // the root's height
      const double want = expected(data, drop);
      EXPECT_NEAR(aux_losses(low, x0, ctx, w).values.at("floor"), want, 1e-7 + 1e-4 * want)
          << "lowest " << lowest << " drop " << drop;
      if (lowest < 0 || drop > 0.05) EXPECT_GT(want, 0);
    }
  }
  // Raised, nothing sinks.
  const at::Tensor x0 = features(placed(0.0));
  at::Tensor high = x0.clone();
  high.select(2, 3 * J + 1).add_(0.05);
  EXPECT_NEAR(aux_losses(high, x0, ctx, w).values.at("floor"), 0, 1e-12);
}

TEST(AuxLosses, HeadLossIsTheHeadsRotationError) {
  // The whole motion turned 30 degrees about the vertical: every world rotation is R_y(30) W,
  // so ||R_y W - W||^2 = ||R_y - I||^2 = 4 (1 - cos 30) over the 9 entries of every frame.
  Motion m = test::make_motion("ZXY", 40, 30);
  scale_motion(m, 0.01);
  Motion turned = m;
  transform_motion(turned, 30 * M_PI / 180, Eigen::Vector3d::Zero());
  auto features = [](const Motion& q) {
    FeatureMatrix f = motion_to_features(q);
    return torch::from_blob(f.data(), {1, f.rows(), f.cols()}, torch::kFloat32).clone();
  };
  const at::Tensor x0 = features(m), x_turned = features(turned);
  AuxLossContext ctx;
  ctx.skeleton = m.skeleton;
  ctx.mean = torch::zeros({x0.size(2)});
  ctx.std = torch::ones({x0.size(2)});
  ctx.head = head_joint(m.skeleton);
  TrainConfig w;
  w.loss_head = 2;
  w.loss_head_velocity = 1;
  ASSERT_TRUE(any_aux_loss(w));
  AuxLosses same = aux_losses(x0, x0, ctx, w);
  EXPECT_NEAR(same.values.at("head"), 0, 1e-12);
  EXPECT_NEAR(same.values.at("head_velocity"), 0, 1e-12);
  AuxLosses off = aux_losses(x_turned, x0, ctx, w);
  EXPECT_NEAR(off.values.at("head"), 4 * (1 - std::cos(30 * M_PI / 180)) / 9, 1e-5);
  // Held still at the first frame: the velocity term is the data's own head rate, squared.
  const int64_t K = x0.size(1);
  at::Tensor still = x0.narrow(1, 0, 1).expand({1, K, x0.size(2)}).contiguous();
  const std::vector<Eigen::Quaterniond> rot = world_rotations(m);
  const int J = m.joints();
  double want = 0;
  for (int64_t k = 0; k + 1 < K; ++k) {
    const Eigen::Matrix3d d = (rot[(k + 1) * J + ctx.head].toRotationMatrix() -
                               rot[k * J + ctx.head].toRotationMatrix()) *
                              m.fps;
    want += d.squaredNorm() / 9 / (K - 1);
  }
  AuxLosses held = aux_losses(still, x0, ctx, w);
  EXPECT_NEAR(held.values.at("head_velocity"), want, 1e-3 * want);
  EXPECT_GT(want, 0.01);
  // No head joint known: no head terms.
  ctx.head = -1;
  EXPECT_EQ(aux_losses(x_turned, x0, ctx, w).values.count("head"), 0u);
}

TEST(LearningRate, WarmUpThenCosine) {
  TrainConfig t;
  t.lr = 1e-3;
  EXPECT_DOUBLE_EQ(learning_rate(t, 0, 100), 1e-3);  // constant, no warm-up
  t.warmup_steps = 10;
  EXPECT_DOUBLE_EQ(learning_rate(t, 0, 100), 1e-4);
  EXPECT_DOUBLE_EQ(learning_rate(t, 9, 100), 1e-3);
  EXPECT_DOUBLE_EQ(learning_rate(t, 50, 100), 1e-3);
  t.lr_schedule = "cosine";
  EXPECT_DOUBLE_EQ(learning_rate(t, 10, 110), 1e-3);
  EXPECT_NEAR(learning_rate(t, 60, 110), 5e-4, 1e-12);  // half way: half the rate
  EXPECT_NEAR(learning_rate(t, 110, 110), 0, 1e-12);
}

TEST(Normalisation, DimGroupAndFloor) {
  // J = 2: rotation channels (0.3, 0.4, 0.0001) and (1, 1, 1); root position, displacement.
  std::vector<float> raw = {0.3f, 0.4f, 1e-4f, 1, 1, 1, 2, 0.05f, 2, 0.01f, 1e-4f, 0.01f};
  EXPECT_EQ(normalisation_std(raw, "dim", 0.1), raw);
  auto g = normalisation_std(raw, "group", 0.1);
  const float rms = std::sqrt((0.09f + 0.16f + 1e-8f) / 3);
  EXPECT_NEAR(g[0], rms, 1e-6);
  EXPECT_NEAR(g[2], rms, 1e-6);
  EXPECT_NEAR(g[4], 1, 1e-6);
  EXPECT_EQ(g[7], 0.05f);  // root channels stay per dimension
  auto f = normalisation_std(raw, "floor", 0.1);
  const double rot_mean = (0.3 + 0.4 + 1e-4 + 3) / 6;
  EXPECT_NEAR(f[2], 0.1 * rot_mean, 1e-6);
  EXPECT_EQ(f[0], 0.3f);
  EXPECT_NEAR(f[7], 0.1 * (2 + 0.05 + 2) / 3, 1e-6);
  EXPECT_NEAR(f[10], 0.1 * (0.01 + 1e-4 + 0.01) / 3, 1e-7);
  EXPECT_THROW(normalisation_std(raw, "global", 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace sa
