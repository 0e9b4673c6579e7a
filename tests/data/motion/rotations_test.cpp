#include "data/motion/rotations.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sa {
namespace {

const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

TEST(Rotations, EulerMatrixRoundTripEveryOrder) {
  for (const char* name : kOrders) {
    EulerOrder order = parse_euler_order(name);
    for (double a : {-2.5, -0.4, 0.0, 0.3, 1.2, 3.0}) {
      Eigen::Vector3d angles(a, 0.9 * std::sin(3 * a), 0.5 - a);
      Eigen::Matrix3d m = euler_to_matrix(angles, order);
      Eigen::Matrix3d back = euler_to_matrix(matrix_to_euler(m, order), order);
      EXPECT_LT((m - back).norm(), 1e-12) << name << " " << a;
    }
    // Gimbal lock: the middle angle at +-90 degrees.
    Eigen::Matrix3d lock = euler_to_matrix({0.4, M_PI / 2, -0.3}, order);
    EXPECT_LT((euler_to_matrix(matrix_to_euler(lock, order), order) - lock).norm(), 1e-9) << name;
  }
}

TEST(Rotations, EulerNearThePreviousAnglesKeepsTheRotationAndTheCurve) {
  const double deg = M_PI / 180;
  for (const char* name : kOrders) {
    const EulerOrder order = parse_euler_order(name);
    // The same rotation as the principal angles, whatever `near` is.
    for (double a : {-2.5, -0.4, 0.3, 3.0}) {
      const Eigen::Matrix3d m = euler_to_matrix({a, 0.9 * std::sin(3 * a), 0.5 - a}, order);
      for (const Eigen::Vector3d near : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(7, -4, 12)}) {
        const Eigen::Vector3d e = matrix_to_euler_near(m, order, near);
        EXPECT_LT((euler_to_matrix(e, order) - m).norm(), 1e-12) << name;
        for (int n = 0; n < 3; ++n) EXPECT_LE(std::abs(e[n] - near[n]), M_PI + 1e-9) << name;
      }
    }
    // A turn past 180 degrees continues: 179 then 181, not -179.
    const Eigen::Vector3d at179(179 * deg, 10 * deg, -20 * deg);
    const Eigen::Vector3d e181 = matrix_to_euler_near(
        euler_to_matrix({181 * deg, 10 * deg, -20 * deg}, order), order, at179);
    EXPECT_LT((e181 - Eigen::Vector3d(181 * deg, 10 * deg, -20 * deg)).norm(), 1e-9) << name;
    // The middle angle across the lock, -89.9 to -90.1 degrees: the principal angles flip the
    // first and last by 180 degrees (the middle one stays in [-90, 90]); from the previous
    // frame's, all three move 0.2 degrees at most.
    const Eigen::Vector3d before(30 * deg, -89.9 * deg, 40 * deg);
    const Eigen::Matrix3d after = euler_to_matrix({30 * deg, -90.1 * deg, 40 * deg}, order);
    const Eigen::Vector3d principal = matrix_to_euler(after, order);
    EXPECT_GT(std::abs(principal[0] - before[0]), 170 * deg) << name;
    const Eigen::Vector3d e = matrix_to_euler_near(after, order, before);
    EXPECT_LT((e - Eigen::Vector3d(30 * deg, -90.1 * deg, 40 * deg)).norm(), 1e-9) << name;
    // At the lock itself the first angle stays the previous frame's; the last takes the rest.
    const Eigen::Matrix3d lock = euler_to_matrix({0.4, -M_PI / 2, -0.3}, order);
    const Eigen::Vector3d l = matrix_to_euler_near(lock, order, {0.5, -1.5, 0});
    EXPECT_DOUBLE_EQ(l[0], 0.5) << name;
    EXPECT_LT((euler_to_matrix(l, order) - lock).norm(), 1e-9) << name;
  }
}

TEST(Rotations, EulerOrderMeansLeftToRightProduct) {
  Eigen::Matrix3d m = euler_to_matrix({0.1, 0.2, 0.3}, parse_euler_order("ZXY"));
  Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix();
  EXPECT_LT((m - expected).norm(), 1e-14);
  EXPECT_EQ(euler_order_name(parse_euler_order("yxz")), "YXZ");
  EXPECT_THROW(parse_euler_order("XXY"), std::invalid_argument);
  EXPECT_THROW(parse_euler_order("XY"), std::invalid_argument);
}

TEST(Rotations, ExpLogRoundTripAndKnownAnswer) {
  Eigen::Vector3d v(0.3, -1.1, 0.7);
  EXPECT_LT((quat_log(quat_exp(v)) - v).norm(), 1e-12);
  Eigen::Vector3d tiny(1e-10, -2e-10, 0);
  EXPECT_LT((quat_log(quat_exp(tiny)) - tiny).norm(), 1e-15);
  // A quarter turn about Z.
  Eigen::Matrix3d m = expmap_to_matrix({0, 0, M_PI / 2});
  EXPECT_LT((m * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((matrix_to_expmap(m) - Eigen::Vector3d(0, 0, M_PI / 2)).norm(), 1e-12);
  // log picks the angle in [0, pi] for q and -q alike.
  Eigen::Quaterniond q = quat_exp(v);
  EXPECT_LT((quat_log(Eigen::Quaterniond(-q.coeffs())) - v).norm(), 1e-12);
}

TEST(Rotations, SlerpHalfwayAndShortArc) {
  Eigen::Quaterniond a = quat_from_yaw(0.2), b = quat_from_yaw(1.0);
  EXPECT_LT(quat_slerp(a, b, 0.5).angularDistance(quat_from_yaw(0.6)), 1e-12);
  Eigen::Quaterniond nb(-b.coeffs());
  EXPECT_LT(quat_slerp(a, nb, 0.5).angularDistance(quat_from_yaw(0.6)), 1e-12);
}

}  // namespace
}  // namespace sa
