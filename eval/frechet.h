// Fréchet distance between Gaussian fits, in double:
//   FD = |mu1 - mu2|^2 + tr(S1 + S2 - 2 (S1^1/2 S2 S1^1/2)^1/2)
// with both square roots through symmetric eigendecompositions, negative eigenvalues (round-
// off on rank-deficient covariances) clamped to zero. Gaussians are kept as sufficient
// statistics (count, sum, sum of outer products) so sets merge, bootstrap and leave one
// clip out without touching the samples again.
#pragma once

#include <Eigen/Core>

namespace sa::eval {

struct GaussianStats {
  double n = 0;
  Eigen::VectorXd sum;
  Eigen::MatrixXd outer;

  explicit GaussianStats(int dim = 0);
  // Adds every row of `samples` [N, dim].
  void add(const Eigen::MatrixXd& samples);
  void add(const GaussianStats& other, double weight = 1.0);
  Eigen::VectorXd mean() const;
  Eigen::MatrixXd covariance() const;  // unbiased (n - 1)
};

double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1,
                        const Eigen::VectorXd& mu2, const Eigen::MatrixXd& s2);
double frechet_distance(const GaussianStats& a, const GaussianStats& b);

}  // namespace sa::eval
