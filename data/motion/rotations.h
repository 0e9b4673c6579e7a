// Rotation conversions with Eigen: Euler angles in any axis order, matrices, quaternions and
// exponential maps (scaled angle-axis). Angles in radians unless a name says degrees.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace sa {

// The axes of an Euler rotation in the order they are listed: "ZXY" -> {2, 0, 1}, meaning
// R = Rz(a0) * Rx(a1) * Ry(a2) (BVH convention: channels multiply left to right).
using EulerOrder = std::array<int, 3>;

// Parses "XYZ", "zxy"... (three distinct axes); throws std::invalid_argument otherwise.
EulerOrder parse_euler_order(const std::string& text);
std::string euler_order_name(const EulerOrder& order);

Eigen::Matrix3d euler_to_matrix(const Eigen::Vector3d& angles, const EulerOrder& order);
// The angles with the middle one in [-pi/2, pi/2]; at gimbal lock the last angle is 0.
Eigen::Vector3d matrix_to_euler(const Eigen::Matrix3d& m, const EulerOrder& order);
// The angles of `m` nearest `near` (the previous frame's, for curves without jumps): of the two
// solutions, (a, b, c) and (a + pi, pi - b, c + pi), each angle moved by whole turns to lie
// within pi of `near`'s, the one with the smaller squared distance. At gimbal lock, where only a
// sum or difference of the first and last angles is defined, the first stays at `near`'s. What
// an animation tool's Euler filter does: the rotation is the same, the channels need not turn
// a whole turn or jump by 180 degrees where the rotation moves a little (a seated thigh at 90
// degrees of pitch in ZXY order crossing the lock).
Eigen::Vector3d matrix_to_euler_near(const Eigen::Matrix3d& m, const EulerOrder& order,
                                     const Eigen::Vector3d& near);

// Exponential map (axis * angle, |v| = angle) -> unit quaternion. See Grassia, "Practical
// parameterization of rotations using the exponential map" (1998).
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v, double eps = 1e-8);
// Unit quaternion -> exponential map with angle in [0, pi] (the w >= 0 hemisphere).
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q, double eps = 1e-8);

Eigen::Matrix3d expmap_to_matrix(const Eigen::Vector3d& v);
Eigen::Vector3d matrix_to_expmap(const Eigen::Matrix3d& m);

// Spherical interpolation along the shorter arc; t in [0, 1].
Eigen::Quaterniond quat_slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

// The rotation about +Y by `yaw` radians.
Eigen::Quaterniond quat_from_yaw(double yaw);

}  // namespace sa
