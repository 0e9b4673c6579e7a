#include "data/motion/rotations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sa {

EulerOrder parse_euler_order(const std::string& text) {
  if (text.size() != 3) throw std::invalid_argument("Euler order must have 3 axes: " + text);
  EulerOrder order{};
  for (int i = 0; i < 3; ++i) {
    char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
    if (c < 'X' || c > 'Z')
      throw std::invalid_argument("Euler order axis must be X, Y or Z: " + text);
    order[i] = c - 'X';
  }
  if (order[0] == order[1] || order[1] == order[2] || order[0] == order[2]) {
    throw std::invalid_argument("Euler order needs three distinct axes: " + text);
  }
  return order;
}

std::string euler_order_name(const EulerOrder& order) {
  std::string s;
  for (int a : order) s.push_back(static_cast<char>('X' + a));
  return s;
}

Eigen::Matrix3d euler_to_matrix(const Eigen::Vector3d& angles, const EulerOrder& order) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    m = m * Eigen::AngleAxisd(angles[i], Eigen::Vector3d::Unit(order[i])).toRotationMatrix();
  }
  return m;
}

namespace {

// For R = Ri(a) Rj(b) Rk(c): s = +1 for cyclic (i, j, k) and -1 otherwise.
double order_sign(const EulerOrder& order) {
  return ((order[1] - order[0] + 3) % 3 == 1) ? 1.0 : -1.0;
}

// sin b of the middle angle, and whether b is at +-90 degrees (gimbal lock).
double sin_middle(const Eigen::Matrix3d& m, const EulerOrder& order) {
  return std::clamp(order_sign(order) * m(order[0], order[2]), -1.0, 1.0);
}
bool at_gimbal_lock(double sin_b) { return std::abs(sin_b) >= 1.0 - 1e-12; }

// `x` moved by whole turns to within pi of `near`.
double nearest_turn(double x, double near) {
  return x + 2 * M_PI * std::round((near - x) / (2 * M_PI));
}

}  // namespace

// For R = Ri(a) Rj(b) Rk(c): sin b = s R(i,k); a = atan2(-s R(j,k), R(k,k));
// c = atan2(-s R(i,j), R(i,i)).
Eigen::Vector3d matrix_to_euler(const Eigen::Matrix3d& m, const EulerOrder& order) {
  const int i = order[0], j = order[1], k = order[2];
  const double s = order_sign(order);
  const double sb = sin_middle(m, order);
  double b = std::asin(sb);
  double a, c;
  if (!at_gimbal_lock(sb)) {
    a = std::atan2(-s * m(j, k), m(k, k));
    c = std::atan2(-s * m(i, j), m(i, i));
  } else {
    a = std::atan2(s * m(k, j), m(j, j));
    c = 0.0;
  }
  return {a, b, c};
}

Eigen::Vector3d matrix_to_euler_near(const Eigen::Matrix3d& m, const EulerOrder& order,
                                     const Eigen::Vector3d& near) {
  const Eigen::Vector3d e = matrix_to_euler(m, order);
  if (at_gimbal_lock(sin_middle(m, order))) {
    // Gimbal lock: keep the first angle, the middle one as solved; the last is what is left,
    // the rotation about axis k of (Ri(a) Rj(b))^T m.
    const double a = near[0];
    const double b = nearest_turn(e[1], near[1]);
    const Eigen::Matrix3d rest = euler_to_matrix({a, b, 0}, order).transpose() * m;
    // A rotation about k by c: rest(k1, k2) = -sin c, rest(k2, k1) = sin c for (k, k1, k2) cyclic.
    const int k = order[2], k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const double c = std::atan2(rest(k2, k1) - rest(k1, k2), rest(k1, k1) + rest(k2, k2));
    return {a, b, nearest_turn(c, near[2])};
  }
  Eigen::Vector3d best = e;  // a non-finite rotation: its angles as they are
  double best_d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& cand : {e, Eigen::Vector3d(e[0] + M_PI, M_PI - e[1], e[2] + M_PI)}) {
    Eigen::Vector3d v;
    for (int n = 0; n < 3; ++n) v[n] = nearest_turn(cand[n], near[n]);
    const double d = (v - near).squaredNorm();
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v, double eps) {
  double angle = v.norm();
  if (angle < eps) {
    Eigen::Quaterniond q(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z());
    return q.normalized();
  }
  Eigen::Vector3d axis = v / angle;
  double s = std::sin(0.5 * angle);
  return Eigen::Quaterniond(std::cos(0.5 * angle), axis.x() * s, axis.y() * s, axis.z() * s);
}

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in, double eps) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Eigen::Vector3d xyz = q.vec();
  double sin_half = xyz.norm();
  if (sin_half < eps) return 2.0 * xyz;
  double angle = 2.0 * std::atan2(sin_half, q.w());
  return xyz * (angle / sin_half);
}

Eigen::Matrix3d expmap_to_matrix(const Eigen::Vector3d& v) {
  return quat_exp(v).toRotationMatrix();
}

Eigen::Vector3d matrix_to_expmap(const Eigen::Matrix3d& m) {
  return quat_log(Eigen::Quaterniond(m));
}

Eigen::Quaterniond quat_slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t) {
  return a.slerp(t, b.dot(a) < 0 ? Eigen::Quaterniond(-b.coeffs()) : b);
}

Eigen::Quaterniond quat_from_yaw(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
}

}  // namespace sa
