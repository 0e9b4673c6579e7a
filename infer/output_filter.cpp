#include "infer/output_filter.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "data/motion/rotations.h"
#include "infer/projection.h"

namespace sa {

void smooth_features(FeatureMatrix& f, int joints, int translated, double sigma, int from) {
  const int K = static_cast<int>(f.rows());
  if (sigma <= 0 || K < 2 || from >= K) return;
  from = std::max(from, 0);
  auto smooth_column = [&](std::vector<double> v) { return gaussian_smooth(v, sigma); };
  for (int j = 0; j < joints; ++j) {
    std::vector<double> c[4];
    Eigen::Quaterniond prev = Eigen::Quaterniond::Identity();
    for (int k = 0; k < K; ++k) {
      Eigen::Quaterniond q =
          quat_exp(Eigen::Vector3d(f(k, 3 * j), f(k, 3 * j + 1), f(k, 3 * j + 2)));
      if (k > 0 && q.coeffs().dot(prev.coeffs()) < 0) q.coeffs() = -q.coeffs();
      prev = q;
      for (int a = 0; a < 4; ++a) c[a].push_back(q.coeffs()[a]);
    }
    for (auto& col : c) col = smooth_column(col);
    for (int k = from; k < K; ++k) {
      Eigen::Quaterniond q(c[3][k], c[0][k], c[1][k], c[2][k]);  // coeffs are x, y, z, w
      const Eigen::Vector3d v = quat_log(q.normalized());
      for (int a = 0; a < 3; ++a) f(k, 3 * j + a) = static_cast<float>(v[a]);
    }
  }
  std::vector<int> vector_columns;
  for (int a = 0; a < 3; ++a) vector_columns.push_back(3 * joints + a);  // root position
  for (int t = 0; t < translated; ++t)
    for (int a = 0; a < 3; ++a) vector_columns.push_back(3 * joints + 6 + 3 * t + a);
  for (int col : vector_columns) {
    std::vector<double> v(K);
    for (int k = 0; k < K; ++k) v[k] = f(k, col);
    v = smooth_column(v);
    for (int k = from; k < K; ++k) f(k, col) = static_cast<float>(v[k]);
  }
  for (int k = std::max(from, 1); k < K; ++k)
    for (int a = 0; a < 3; ++a)
      f(k, 3 * joints + 3 + a) = f(k, 3 * joints + a) - f(k - 1, 3 * joints + a);
}

}  // namespace sa
