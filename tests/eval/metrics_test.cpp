// Known answers for the Fréchet distance, the per-clip metrics and GENEA's pieces.
#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <numeric>
#include <random>

#include "data/motion/joint_sets.h"
#include "eval/frechet.h"
#include "eval/genea.h"
#include "tests/data/motion/motion_fixtures.h"

namespace sa::eval {
namespace {

Eigen::MatrixXd gaussian_samples(int n, const Eigen::VectorXd& mu, const Eigen::MatrixXd& cov,
                                 uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd l = cov.llt().matrixL();
  Eigen::MatrixXd out(n, mu.size());
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd z(mu.size());
    for (int k = 0; k < mu.size(); ++k) z(k) = g(rng);
    out.row(i) = (mu + l * z).transpose();
  }
  return out;
}

TEST(Frechet, OfASetWithItselfIsZero) {
  Eigen::MatrixXd cov(3, 3);
  cov << 2, 0.5, 0.1, 0.5, 1, 0.2, 0.1, 0.2, 0.5;
  Eigen::MatrixXd x = gaussian_samples(500, Eigen::Vector3d(1, 2, 3), cov, 1);
  GaussianStats a, b;
  a.add(x), b.add(x);
  EXPECT_NEAR(frechet_distance(a, b), 0.0, 1e-9);
}

TEST(Frechet, MatchesTheClosedForm) {
  // Diagonal covariances: FD = |mu1 - mu2|^2 + sum (sqrt(s1) - sqrt(s2))^2.
  Eigen::Vector3d m1(0, 0, 0), m2(1, -2, 0.5);
  Eigen::MatrixXd s1 = Eigen::Vector3d(1, 4, 9).asDiagonal(),
                  s2 = Eigen::Vector3d(4, 1, 9).asDiagonal();
  EXPECT_NEAR(frechet_distance(m1, s1, m2, s2), 1 + 4 + 0.25 + 1 + 1 + 0, 1e-10);
  // Rotated by the same orthogonal matrix: the same distance (the trace term is invariant).
  Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(frechet_distance(r * m1, r * s1 * r.transpose(), r * m2, r * s2 * r.transpose()),
              7.25, 1e-9);
  // Non-commuting 2-D case against the explicit formula tr(S1 + S2 - 2 sqrt(S1 S2)) computed by
  // the eigenvalues of S1 S2 (real, non-negative for SPD S1, S2).
  Eigen::Matrix2d a, b;
  a << 2, 1, 1, 2;
  b << 1, 0, 0, 3;
  Eigen::EigenSolver<Eigen::Matrix2d> es(a * b);
  double cross = es.eigenvalues().real().cwiseSqrt().sum();
  EXPECT_NEAR(frechet_distance(Eigen::Vector2d::Zero(), a, Eigen::Vector2d::Zero(), b),
              a.trace() + b.trace() - 2 * cross, 1e-10);
  // A rank-deficient covariance (round-off negative eigenvalues) stays finite and >= 0.
  Eigen::MatrixXd rank1 = Eigen::Vector3d(1, 1, 1) * Eigen::RowVector3d(1, 1, 1);
  double fd = frechet_distance(m1, rank1, m1, rank1);
  EXPECT_GE(fd, 0.0);
  EXPECT_LT(fd, 1e-6);
  // Sufficient statistics give the sample estimate.
  Eigen::MatrixXd x = gaussian_samples(20000, m2, s2, 3);
  GaussianStats st;
  st.add(x);
  EXPECT_NEAR(frechet_distance(st.mean(), st.covariance(), m2, s2), 0.0, 0.02);
}

TEST(Dmss, ShiftedCopyIsOneAndIndependentNoiseNearZero) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  const int F = 300, J = 6;
  Eigen::MatrixXd a(F, J), b(F, J), noise(F, J);
  for (int f = 0; f < F; ++f)
    for (int j = 0; j < J; ++j) a(f, j) = g(rng), noise(f, j) = g(rng);
  for (int f = 0; f < F; ++f) b.row(f) = a.row(std::max(0, f - 3));  // II follows I by 3 frames
  EXPECT_NEAR(dmss(a, b), 1.0, 1e-9);
  EXPECT_NEAR(dmss(b, a), 1.0, 1e-9);
  double independent = dmss(a, noise);
  EXPECT_LT(std::abs(independent), 0.2) << independent;
}

TEST(BeatAlign, BeatsOnTheOnsetsScoreOne) {
  std::vector<double> onsets = {0.5, 1.2, 2.0, 3.1};
  EXPECT_DOUBLE_EQ(beat_align(onsets, onsets), 1.0);
  // One beat 0.1 s off (sigma 0.1): exp(-0.5) for that beat.
  EXPECT_NEAR(beat_align({0.5, 1.3}, onsets), 0.5 * (1 + std::exp(-0.5)), 1e-12);
  EXPECT_DOUBLE_EQ(beat_align({}, onsets), 0.0);
  // Motion beats come from speed minima: a hand moving with speed |sin(pi t)| stops at every
  // whole second.
  const double fps = 30;
  Positions p = Positions::Zero(121, 3);
  double x = 0;
  for (int f = 1; f < 121; ++f) {
    x += std::abs(std::sin(M_PI * (f - 0.5) / fps)) / fps;
    p(f, 0) = x;
  }
  auto beats = motion_beats(p, {0}, fps);
  ASSERT_EQ(beats.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(beats[k], k + 1.0, 1.0 / fps);
  // Onset peaks above mean + 1 std.
  std::vector<double> strength(200, 0.0);
  strength[50] = 5, strength[120] = 4, strength[121] = 1;
  auto on = audio_onsets(strength, 100.0);
  ASSERT_EQ(on.size(), 2u);
  EXPECT_DOUBLE_EQ(on[0], 0.5);
  EXPECT_DOUBLE_EQ(on[1], 1.2);
}

TEST(FootSkate, PlantedFootIsZeroSlidingFootItsSpeed) {
  const double fps = 30;
  const int feet[2] = {0, 1};
  Positions p = Positions::Zero(60, 6);
  for (int f = 0; f < 60; ++f) p(f, 3) = 0.5, p(f, 4) = 0.02;  // both planted
  EXPECT_DOUBLE_EQ(foot_skate(p, feet, fps), 0.0);
  for (int f = 0; f < 60; ++f) p(f, 0) = 0.01 * f;  // foot 0 slides 0.3 m/s on the floor
  EXPECT_NEAR(foot_skate(p, feet, fps), 0.5 * 0.3, 1e-9);
  for (int f = 0; f < 60; ++f) p(f, 1) = 0.02 * f;  // foot 0 also rises at 0.6 m/s: no contact
  EXPECT_DOUBLE_EQ(foot_skate(p, feet, fps), 0.0);
}

// Div_k as audio2photoreal's var_k: the temporal variance of the pose parameters (here each
// non-root joint's rotation vector), averaged over them.
TEST(DivK, TemporalVarianceOfTheJointRotations) {
  Motion m;
  m.skeleton.names = {"Hips", "Arm", "Hand"};
  m.skeleton.parents = {-1, 0, 1};
  m.skeleton.offsets = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0.3, 0),
                        Eigen::Vector3d(0, 0.3, 0)};
  m.skeleton.end_sites.resize(3);
  m.frames = 40;
  m.root_positions.assign(40, Eigen::Vector3d::Zero());
  const double a = 0.4;
  for (int f = 0; f < 40; ++f) {
    // The root turns a full half circle (its facing, not a pose parameter); the arm swings
    // ±a about Z; the hand holds a fixed bend.
    m.rotations.push_back(
        Eigen::Quaterniond(Eigen::AngleAxisd(f * 0.08, Eigen::Vector3d::UnitY())));
    m.rotations.push_back(
        Eigen::Quaterniond(Eigen::AngleAxisd(f % 2 ? a : -a, Eigen::Vector3d::UnitZ())));
    m.rotations.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX())));
  }
  // Arm: variance a² in its z component; every other component constant: the mean over the
  // 2 joints' 6 components is a² / 6.
  EXPECT_NEAR(div_k(m), a * a / 6, 1e-12);
  for (int f = 0; f < 40; ++f) m.rot(f, 1) = Eigen::Quaterniond::Identity();
  EXPECT_NEAR(div_k(m), 0.0, 1e-12);  // a held pose does not vary
}

TEST(DivKinetic, MeanPairwiseDistanceOfStandardisedFeatures) {
  Eigen::MatrixXd f(3, 2);
  f << 0, 0, 3, 0, 0, 4;
  auto per = div_kinetic(f, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  EXPECT_NEAR(per[0], (3 + 4) / 2.0, 1e-12);
  EXPECT_NEAR(per[1], (3 + 5) / 2.0, 1e-12);
  EXPECT_NEAR(per[2], (4 + 5) / 2.0, 1e-12);
  auto scaled = div_kinetic(2 * f, Eigen::Vector2d::Zero(), Eigen::Vector2d(2, 2));
  EXPECT_NEAR(scaled[0], per[0], 1e-12);
  // Kinetic features: a joint moving at 1 m/s horizontally has mean squared speed 1.
  Positions p = Positions::Zero(31, 3);
  for (int f = 0; f < 31; ++f) p(f, 0) = f / 30.0;
  Eigen::VectorXd k = kinetic_features(p, 30);
  EXPECT_NEAR(k(0), 1.0, 1e-9);
  EXPECT_NEAR(k(1), 0.0, 1e-12);
  EXPECT_NEAR(k(2), 0.0, 1e-9);
}

TEST(Fdd, GrowsAsThePairIsPerturbedMore) {
  Motion m = test::make_motion("ZXY", 150, 30);
  JointSets js = joint_sets(m.skeleton);
  EXPECT_EQ(m.skeleton.names[js.head], "Head");
  EXPECT_EQ(m.skeleton.names[js.hand[0]], "LeftHand");
  EXPECT_EQ(m.skeleton.names[js.foot[1]], "RightFoot");
  Positions a = positions_of(m);
  Positions b = a;
  for (int f = 0; f < b.rows(); ++f)
    for (int j = 0; j < b.cols() / 3; ++j) b(f, 3 * j) += 1.0;  // B stands 1 m along x
  GaussianStats real;
  real.add(distance_matrices(a, b, js.key()));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  double last = -1;
  for (double level : {0.0, 0.05, 0.15, 0.4}) {
    Positions c = b;
    for (int f = 0; f < c.rows(); ++f) {
      double shift = level * (1 + 0.5 * std::sin(f * 0.1));  // B drifts
      for (int j = 0; j < c.cols() / 3; ++j)
        c(f, 3 * j) += shift, c(f, 3 * j + 2) += level * g(rng);
    }
    GaussianStats gen;
    gen.add(distance_matrices(a, c, js.key()));
    double fd = frechet_distance(real, gen);
    EXPECT_GT(fd, last) << level;
    last = fd;
  }
}

// Constant acceleration a along x (p = a t^2 / 2) on every joint: mean acceleration a, jerk 0;
// a cubic p = j t^3 / 6: jerk j. Both at 30 fps, exact up to rounding.
TEST(Kinematics, AccelerationAndJerkOfKnownTrajectories) {
  const double fps = 30, a = 2.5, j = 40;
  const int frames = 90, joints = 3;
  Positions quad(frames, 3 * joints), cubic(frames, 3 * joints);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    for (int k = 0; k < joints; ++k) {
      quad.block<1, 3>(f, 3 * k) << 0.5 * a * t * t, 1.0 + k, 0.2 * k;
      cubic.block<1, 3>(f, 3 * k) << 0, j * t * t * t / 6, 0;
    }
  }
  EXPECT_NEAR(mean_acceleration(quad, fps), a, 1e-6);
  EXPECT_NEAR(mean_jerk(quad, fps), 0, 1e-4);
  EXPECT_NEAR(mean_jerk(cubic, fps), j, 1e-3);
  // A still pose has neither; too few frames give 0.
  Positions still = Positions::Constant(10, 6, 0.3);
  EXPECT_EQ(mean_acceleration(still, fps), 0);
  EXPECT_EQ(mean_jerk(quad.topRows(3), fps), 0);
}

}  // namespace
}  // namespace sa::eval

namespace sa::eval {
namespace {

// GENEA's pieces on known answers (eval/genea.h); the whole path is Evaluate.RanksPerturbed...
TEST(Genea, HistogramEdgesHellingerAndTheFixedHips) {
  // One sequence, joint 0 left out, joint 1 moving 0.5, then 2, then 1.6167 cm a frame: 15, 60
  // (past the last edge, 49) and 48.5 cm/s at 30 fps.
  GeneaSequence s;
  s.frames = 4, s.joints = 2;
  const double x[] = {0, 0.5, 2.5, 2.5 + 48.5 / 30};
  for (int f = 0; f < 4; ++f) {
    s.positions.push_back(Eigen::Vector3d(100.0 * f, 0, 0));  // joint 0: 3000 cm/s, skipped
    s.positions.push_back(Eigen::Vector3d(x[f], 0, 0));
  }
  GeneaOptions o;
  o.bin_width = 1, o.bin_max = 49;
  int64_t beyond = -1;
  const std::vector<double> h = genea_histogram({s}, 1, {0}, o, &beyond);
  ASSERT_EQ(h.size(), 49u);
  EXPECT_EQ(h[15], 1);  // 15 sits on an edge: the bin it opens
  EXPECT_EQ(h[48], 1);
  EXPECT_EQ(beyond, 1);
  EXPECT_EQ(std::accumulate(h.begin(), h.end(), 0.0), 2);
  // The averages: joint 0's second difference 0, joint 1's |1.5| and |48.5/30 - 2| cm a frame.
  EXPECT_NEAR(genea_average(s, 2), (0 + (1.5 + std::abs(48.5 / 30 - 2)) / 2 * 900) / 2, 1e-9);
  EXPECT_DOUBLE_EQ(hellinger_distance({1, 1}, {2, 2}), 0);
  EXPECT_DOUBLE_EQ(hellinger_distance({1, 0}, {0, 1}), 1);
  EXPECT_NEAR(hellinger_distance({1, 3}, {3, 1}), std::sqrt(1 - 2 * std::sqrt(0.75 * 0.25)), 1e-12);
  // The Talking With Hands rig's root chain body_world -> b_root branches into spine and legs.
  Skeleton twh;
  twh.names = {"body_world", "b_root", "b_spine0", "b_l_upleg", "b_r_upleg"};
  twh.parents = {-1, 0, 1, 1, 1};
  EXPECT_EQ(genea_fixed_hips(twh), std::vector<int>({0, 1}));
}

// eval.genea_literal: the histograms read the flattened positions' columns from 8 on in
// triplets (GENEA's `[:, 8:]`), and the down-sampler drops the last frame.
TEST(Genea, LiteralSlicesColumnsFromEightAndDropsTheLastFrame) {
  // Four joints, 12 columns: one triplet from column 8, (joint 2's z, joint 3's x, joint 3's y).
  // Joint 2 moves 0.3 cm a frame in z, joint 3 0.4 in x: the triplet's norm 0.5, 15 cm/s;
  // joints 0 and 1 move fast (900 cm/s), cut with columns 0-7; joint 3's z (column 11) is the
  // column left over: its motion is never read.
  GeneaSequence s;
  s.frames = 3, s.joints = 4;
  for (int f = 0; f < 3; ++f) {
    s.positions.push_back(Eigen::Vector3d(30.0 * f, 0, 0));
    s.positions.push_back(Eigen::Vector3d(0, 30.0 * f, 0));
    s.positions.push_back(Eigen::Vector3d(5, 5, 0.3 * f));
    s.positions.push_back(Eigen::Vector3d(0.4 * f, 0, 1000.0 * f));
  }
  GeneaOptions o;
  o.bin_width = 1, o.bin_max = 49, o.literal = true;
  int64_t beyond = -1;
  const std::vector<double> h = genea_histogram({s}, 1, {0}, o, &beyond);
  EXPECT_EQ(h[15], 2);  // both frame differences, one triplet each
  EXPECT_EQ(std::accumulate(h.begin(), h.end(), 0.0), 2);
  EXPECT_EQ(beyond, 0);
  // By joints (the default), joint 3's z motion is read (past the last bin) and joint 2's 9 cm/s.
  o.literal = false;
  const std::vector<double> by_joint = genea_histogram({s}, 1, {0, 1}, o, &beyond);
  EXPECT_EQ(by_joint[9], 2);
  EXPECT_EQ(beyond, 2);
  // PyMO's values[0:-1:rate]: 7 frames at 30 fps keep 6, at 60 fps 0, 2, 4 (frame 6 is the last).
  Motion m = test::make_motion("ZXY", 7, 30);
  EXPECT_EQ(genea_sequence(m).frames, 7);
  EXPECT_EQ(genea_sequence(m, true).frames, 6);
  m.fps = 60;
  EXPECT_EQ(genea_sequence(m).frames, 4);
  EXPECT_EQ(genea_sequence(m, true).frames, 3);
}

}  // namespace
}  // namespace sa::eval
