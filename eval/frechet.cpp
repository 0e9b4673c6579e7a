#include "eval/frechet.h"

#include <Eigen/Eigenvalues>

namespace sa::eval {
namespace {

Eigen::MatrixXd sym_sqrt(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()));
  Eigen::VectorXd root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

GaussianStats::GaussianStats(int dim)
    : sum(Eigen::VectorXd::Zero(dim)), outer(Eigen::MatrixXd::Zero(dim, dim)) {}

void GaussianStats::add(const Eigen::MatrixXd& samples) {
  if (sum.size() == 0) *this = GaussianStats(static_cast<int>(samples.cols()));
  n += static_cast<double>(samples.rows());
  sum += samples.colwise().sum().transpose();
  outer.noalias() += samples.transpose() * samples;
}

void GaussianStats::add(const GaussianStats& o, double weight) {
  if (o.sum.size() == 0) return;  // nothing added to it yet
  if (sum.size() == 0) *this = GaussianStats(static_cast<int>(o.sum.size()));
  n += weight * o.n;
  sum += weight * o.sum;
  outer += weight * o.outer;
}

Eigen::VectorXd GaussianStats::mean() const { return sum / n; }

Eigen::MatrixXd GaussianStats::covariance() const {
  Eigen::VectorXd mu = mean();
  return (outer - n * mu * mu.transpose()) / std::max(1.0, n - 1);
}

double frechet_distance(const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1,
                        const Eigen::VectorXd& mu2, const Eigen::MatrixXd& s2) {
  Eigen::MatrixXd r1 = sym_sqrt(s1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(r1 * s2 * r1, Eigen::EigenvaluesOnly);
  double cross = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  double fd = (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2 * cross;
  return std::max(0.0, fd);
}

double frechet_distance(const GaussianStats& a, const GaussianStats& b) {
  return frechet_distance(a.mean(), a.covariance(), b.mean(), b.covariance());
}

}  // namespace sa::eval
