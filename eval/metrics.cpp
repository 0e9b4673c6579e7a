#include "eval/metrics.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "core/smoothing.h"

namespace sa::eval {
namespace {

// Keeps the first of events closer than `gap`.
std::vector<double> thin(const std::vector<double>& t, double gap) {
  std::vector<double> out;
  for (double v : t)
    if (out.empty() || v - out.back() >= gap) out.push_back(v);
  return out;
}

}  // namespace

Positions positions_of(const Motion& m) {
  auto w = world_positions(m);
  const int J = m.joints();
  Positions p(m.frames, 3 * J);
  for (int f = 0; f < m.frames; ++f)
    for (int j = 0; j < J; ++j) p.block<1, 3>(f, 3 * j) = w[f * J + j].transpose();
  return p;
}

std::vector<double> motion_beats(const Positions& p, const std::vector<int>& joints, double fps,
                                 const BeatAlignOptions& o) {
  Eigen::MatrixXd s = joint_speeds(p, joints);
  std::vector<double> speed(s.rows());
  for (int64_t f = 0; f < s.rows(); ++f) speed[f] = s.row(f).mean();
  speed = gaussian_smooth(speed, o.smooth_s * fps);
  std::vector<double> beats;
  for (size_t f = 1; f + 1 < speed.size(); ++f) {
    if (speed[f] < speed[f - 1] && speed[f] <= speed[f + 1]) beats.push_back((f + 0.5) / fps);
  }
  return thin(beats, o.min_separation_s);
}

std::vector<double> audio_onsets(const std::vector<double>& x, double rate,
                                 const BeatAlignOptions& o) {
  if (x.size() < 3) return {};
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  for (double v : x) var += (v - mean) * (v - mean);
  const double threshold = mean + std::sqrt(var / x.size());
  std::vector<double> onsets;
  for (size_t i = 1; i + 1 < x.size(); ++i) {
    if (x[i] > threshold && x[i] > x[i - 1] && x[i] >= x[i + 1]) onsets.push_back(i / rate);
  }
  return thin(onsets, o.min_separation_s);
}

double beat_align(const std::vector<double>& beats, const std::vector<double>& onsets,
                  const BeatAlignOptions& o) {
  if (beats.empty() || onsets.empty()) return 0.0;
  double total = 0;
  for (double b : beats) {
    auto it = std::lower_bound(onsets.begin(), onsets.end(), b);
    double d = 1e9;
    if (it != onsets.end()) d = std::min(d, *it - b);
    if (it != onsets.begin()) d = std::min(d, b - *(it - 1));
    total += std::exp(-d * d / (2 * o.sigma_s * o.sigma_s));
  }
  return total / beats.size();
}

Eigen::MatrixXd joint_speeds(const Positions& p, const std::vector<int>& joints) {
  const int64_t F = p.rows();
  Eigen::MatrixXd s(std::max<int64_t>(0, F - 1), joints.size());
  for (int64_t f = 0; f + 1 < F; ++f)
    for (size_t k = 0; k < joints.size(); ++k)
      s(f, k) = (p.block<1, 3>(f + 1, 3 * joints[k]) - p.block<1, 3>(f, 3 * joints[k])).norm();
  return s;
}

double dmss(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const DmssOptions& o) {
  const int64_t F = std::min(a.rows(), b.rows());
  const int T = o.window, L = o.max_lag;
  double total = 0;
  int windows = 0;
  for (int64_t w = 0; w + T <= F; w += T) {
    double best = -1.0;
    for (int tau = -L; tau <= L; ++tau) {
      // I[tau] and II[-tau] as in the appendix: I from max(tau, 0), II from max(-tau, 0).
      const int n = T - std::abs(tau);
      Eigen::MatrixXd x = a.block(w + std::max(tau, 0), 0, n, a.cols());
      Eigen::MatrixXd y = b.block(w + std::max(-tau, 0), 0, n, b.cols());
      auto zscore = [](Eigen::MatrixXd& m) {
        Eigen::RowVectorXd mu = m.colwise().mean();
        m.rowwise() -= mu;
        Eigen::RowVectorXd sd = (m.colwise().squaredNorm() / m.rows()).cwiseSqrt();
        for (int64_t c = 0; c < m.cols(); ++c) m.col(c) /= std::max(sd(c), 1e-9);
      };
      zscore(x), zscore(y);
      const double denom = std::sqrt(x.squaredNorm() * y.squaredNorm());
      const double r = denom > 0 ? (x.array() * y.array()).sum() / denom : 0.0;
      best = std::max(best, r);
    }
    total += best;
    ++windows;
  }
  return windows ? total / windows : 0.0;
}

double foot_skate(const Positions& p, const int feet[2], double fps, const FootSkateOptions& o) {
  double total = 0;
  int contacts = 0;
  for (int k = 0; k < 2; ++k) {
    const int c = 3 * feet[k];
    const double floor = p.col(c + 1).minCoeff();
    for (int64_t f = 0; f + 1 < p.rows(); ++f) {
      const double y = 0.5 * (p(f, c + 1) + p(f + 1, c + 1));
      const double vy = std::abs(p(f + 1, c + 1) - p(f, c + 1)) * fps;
      if (y - floor > o.contact_height_m || vy > o.contact_speed_mps) continue;
      total += std::hypot(p(f + 1, c) - p(f, c), p(f + 1, c + 2) - p(f, c + 2)) * fps;
      ++contacts;
    }
  }
  return contacts ? total / contacts : 0.0;
}

namespace {

// Mean norm of the n-th finite difference of every joint's position, times fps^n.
double mean_difference_norm(const Positions& p, double fps, int order) {
  static const double kCoefficients[4][4] = {
      {0}, {-1, 1}, {1, -2, 1}, {-1, 3, -3, 1}};  // binomial, alternating
  const int64_t F = p.rows(), J = p.cols() / 3;
  if (F <= order || J == 0) return 0;
  double total = 0;
  for (int64_t f = 0; f + order < F; ++f) {
    for (int64_t j = 0; j < J; ++j) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (int k = 0; k <= order; ++k)
        d += kCoefficients[order][k] * p.block<1, 3>(f + k, 3 * j).transpose();
      total += d.norm();
    }
  }
  return total / double((F - order) * J) * std::pow(fps, order);
}

}  // namespace

double mean_acceleration(const Positions& p, double fps) { return mean_difference_norm(p, fps, 2); }
double mean_jerk(const Positions& p, double fps) { return mean_difference_norm(p, fps, 3); }

Eigen::VectorXd kinetic_features(const Positions& p, double fps) {
  const int J = static_cast<int>(p.cols() / 3);
  Eigen::VectorXd k = Eigen::VectorXd::Zero(3 * J);
  const int64_t F = p.rows();
  if (F < 3) return k;
  for (int j = 0; j < J; ++j) {
    double h = 0, v = 0, acc = 0;
    for (int64_t f = 0; f + 1 < F; ++f) {
      Eigen::Vector3d d = (p.block<1, 3>(f + 1, 3 * j) - p.block<1, 3>(f, 3 * j)).transpose() * fps;
      h += d.x() * d.x() + d.z() * d.z();
      v += d.y() * d.y();
      if (f + 2 < F) {
        Eigen::Vector3d a = (p.block<1, 3>(f + 2, 3 * j) - 2 * p.block<1, 3>(f + 1, 3 * j) +
                             p.block<1, 3>(f, 3 * j))
                                .transpose() *
                            fps * fps;
        acc += a.norm();
      }
    }
    k(3 * j) = h / (F - 1), k(3 * j + 1) = v / (F - 1), k(3 * j + 2) = acc / (F - 2);
  }
  return k;
}

double div_k(const Motion& clip) {
  const int F = clip.frames, J = clip.joints();
  if (F < 2 || J < 2) return 0.0;
  double total = 0;
  for (int j = 1; j < J; ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
    for (int f = 0; f < F; ++f) {
      const Eigen::AngleAxisd aa(clip.rot(f, j).normalized());
      const Eigen::Vector3d v = aa.angle() * aa.axis();
      sum += v, sq += v.cwiseProduct(v);
    }
    const Eigen::Vector3d mean = sum / F;
    total += (sq / F - mean.cwiseProduct(mean)).cwiseMax(0.0).sum();  // population variance
  }
  return total / (3.0 * (J - 1));
}

std::vector<double> div_kinetic(const Eigen::MatrixXd& features, const Eigen::VectorXd& mean,
                                const Eigen::VectorXd& std) {
  const int64_t N = features.rows();
  Eigen::MatrixXd z = features.rowwise() - mean.transpose();
  // A floor of a tenth of the mean column std: near-constant columns do not dominate.
  const double floor = std::max(1e-9, 0.1 * std.mean());
  for (int64_t c = 0; c < z.cols(); ++c) z.col(c) /= std::max(std(c), floor);
  // Pairwise distances through the Gram matrix.
  Eigen::MatrixXd g = z * z.transpose();
  Eigen::VectorXd sq = g.diagonal();
  std::vector<double> per(N, 0.0);
  for (int64_t i = 0; i < N; ++i) {
    double s = 0;
    for (int64_t j = 0; j < N; ++j)
      if (j != i) s += std::sqrt(std::max(0.0, sq(i) + sq(j) - 2 * g(i, j)));
    per[i] = N > 1 ? s / (N - 1) : 0.0;
  }
  return per;
}

Eigen::MatrixXd distance_matrices(const Positions& a, const Positions& b,
                                  const std::vector<int>& key) {
  const int64_t F = std::min(a.rows(), b.rows());
  const int K = static_cast<int>(key.size());
  Eigen::MatrixXd out(F, K * K);
  for (int64_t f = 0; f < F; ++f)
    for (int i = 0; i < K; ++i)
      for (int j = 0; j < K; ++j)
        out(f, i * K + j) = (a.block<1, 3>(f, 3 * key[i]) - b.block<1, 3>(f, 3 * key[j])).norm();
  return out;
}

}  // namespace sa::eval
