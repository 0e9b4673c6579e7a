#include "data/motion/fk_torch.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "data/motion/features.h"
#include "tests/data/motion/motion_fixtures.h"

namespace sa {
namespace {

TEST(FkTorch, ExpmapMatchesEigen) {
  auto v =
      torch::tensor({0.3, -1.1, 0.7, 0.0, 0.0, 0.0, 1e-6, 0.0, 0.0}, torch::kFloat64).view({3, 3});
  auto m = expmap_to_matrix_t(v);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e(v[i][0].item<double>(), v[i][1].item<double>(), v[i][2].item<double>());
    Eigen::Matrix3d ref = expmap_to_matrix(e);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[i][r][c].item<double>(), ref(r, c), 1e-12);
    }
  }
}

TEST(FkTorch, AgreesWithEigenForwardKinematics) {
  Motion m = test::make_motion("ZXY", 20, 30);
  scale_motion(m, 0.01);
  FeatureMatrix f = motion_to_features(m);
  auto feats = torch::from_blob(f.data(), {1, f.rows(), f.cols()}, torch::kFloat32).clone();
  FkResult fk = forward_kinematics(feats.to(torch::kFloat64), m.skeleton);
  auto ref = world_positions(m);
  const int J = m.joints();
  double worst = 0;
  for (int t = 0; t < m.frames; ++t) {
    for (int j = 0; j < J; ++j) {
      for (int k = 0; k < 3; ++k) {
        worst =
            std::max(worst, std::abs(fk.positions[0][t][j][k].item<double>() - ref[t * J + j][k]));
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(FkTorch, GradientsReachHeadAndRoot) {
  Motion m = test::make_motion("ZXY", 4, 30);
  scale_motion(m, 0.01);
  FeatureMatrix f = motion_to_features(m);
  auto feats = torch::from_blob(f.data(), {1, f.rows(), f.cols()}, torch::kFloat32).clone();
  feats.set_requires_grad(true);
  FkResult fk = forward_kinematics(feats, m.skeleton);
  int head = m.skeleton.find("Head");
  fk.positions.select(2, head).sum().backward();
  auto g = feats.grad();
  EXPECT_GT(g.narrow(2, 33, 3).abs().sum().item<double>(), 0.0);  // root position
  EXPECT_GT(g.narrow(2, 0, 3).abs().sum().item<double>(), 0.0);   // root rotation
  EXPECT_TRUE(torch::isfinite(g).all().item<bool>());
  EXPECT_EQ(g.narrow(2, 36, 3).abs().sum().item<double>(), 0.0);  // velocity is unused
}

}  // namespace
}  // namespace sa
