#include "eval/genea.h"

#include <algorithm>
#include <cmath>

#include "data/motion/motion_ops.h"

namespace sa::eval {
namespace {

constexpr double kFps = 30;

// The `order`-th frame difference of joint j at frame f (f + order < frames), in cm.
Eigen::Vector3d difference(const GeneaSequence& s, int order, int f, int j) {
  // Binomial coefficients with alternating signs, as repeated differences give them.
  static const double c[4][4] = {{1, 0, 0, 0}, {-1, 1, 0, 0}, {1, -2, 1, 0}, {-1, 3, -3, 1}};
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int k = 0; k <= order; ++k)
    d += c[order][k] * s.positions[static_cast<size_t>(f + k) * s.joints + j];
  return d;
}

double mean_std(const std::vector<double>& v, double* sd) {
  double m = 0;
  for (double x : v) m += x;
  m = v.empty() ? 0 : m / v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  *sd = v.empty() ? 0 : std::sqrt(s / v.size());
  return m;
}

}  // namespace

std::vector<int> genea_fixed_hips(const Skeleton& s) {
  std::vector<int> out;
  for (int j = 0; j >= 0;) {
    out.push_back(j);
    int children = 0, child = -1;
    for (int k = 0; k < s.size(); ++k)
      if (s.parents[k] == j) ++children, child = k;
    j = children == 1 ? child : -1;
  }
  return out;
}

GeneaSequence genea_sequence(const Motion& motion, bool literal) {
  GeneaSequence s;
  const double ratio = motion.fps / kFps;
  Motion m;
  if (std::abs(ratio - std::round(ratio)) < 1e-9 && std::round(ratio) >= 1) {
    const int k = static_cast<int>(std::round(ratio));
    m = motion;
    // Frames 0, k, 2k, ...: all of them, or (literal) those before the last frame.
    const int used = literal ? std::max(0, motion.frames - 1) : motion.frames;
    m.frames = (used + k - 1) / k;
    m.fps = kFps;
    const int J = motion.joints(), T = motion.translated_count();
    m.rotations.resize(static_cast<size_t>(m.frames) * J);
    m.root_positions.resize(m.frames);
    m.translations.resize(static_cast<size_t>(m.frames) * T);
    for (int f = 0; f < m.frames; ++f) {
      for (int j = 0; j < J; ++j) m.rotations[f * J + j] = motion.rotations[(f * k) * J + j];
      m.root_positions[f] = motion.root_positions[f * k];
      for (int t = 0; t < T; ++t) m.translations[f * T + t] = motion.translations[(f * k) * T + t];
    }
  } else {
    m = resample(motion, kFps);
    s.resampled = true;
    if (literal && m.frames > 0) m = slice_motion(m, 0, m.frames - 1);
  }
  s.frames = m.frames;
  s.joints = m.joints();
  s.positions = world_positions(m);
  for (auto& p : s.positions) p *= 100.0;  // metres -> centimetres
  return s;
}

double genea_average(const GeneaSequence& s, int order) {
  const int n = s.frames - order;
  if (n <= 0 || s.joints == 0) return 0;
  const double scale = std::pow(kFps, order);
  double total = 0;
  for (int j = 0; j < s.joints; ++j) {
    double sum = 0;
    for (int f = 0; f < n; ++f) sum += difference(s, order, f, j).norm();
    total += sum / n * scale;
  }
  return total / s.joints;
}

std::vector<double> genea_histogram(const std::vector<GeneaSequence>& sequences, int order,
                                    const std::vector<int>& skip, const GeneaOptions& o,
                                    int64_t* beyond) {
  const int bins = static_cast<int>(std::lround(o.bin_max / o.bin_width));
  std::vector<double> counts(bins, 0.0);
  int64_t past = 0;
  const double scale = std::pow(kFps, order);
  auto count = [&](double v) {
    if (v > bins * o.bin_width) {
      ++past;
      return;
    }
    // Edges k × width (NumPy's arange): the bin from the quotient, then moved to the one whose
    // edges hold v when rounding put it one off; the last bin holds its right edge.
    int b = std::min(bins - 1, static_cast<int>(std::floor(v / o.bin_width)));
    if (b > 0 && v < b * o.bin_width) --b;
    if (b < bins - 1 && v >= (b + 1) * o.bin_width) ++b;
    counts[b] += 1;
  };
  for (const GeneaSequence& s : sequences) {
    if (o.literal) {
      const int first = kGeneaLiteralFirstColumn, triplets = (3 * s.joints - first) / 3;
      for (int f = 0; f + order < s.frames; ++f) {
        std::vector<double> d(3 * s.joints);  // the flattened difference, column by column
        for (int j = 0; j < s.joints; ++j) {
          const Eigen::Vector3d dj = difference(s, order, f, j);
          for (int a = 0; a < 3; ++a) d[3 * j + a] = dj[a];
        }
        for (int t = 0; t < triplets; ++t) {
          const double* c = d.data() + first + 3 * t;
          count(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) * scale);
        }
      }
      continue;
    }
    for (int j = 0; j < s.joints; ++j) {
      if (std::find(skip.begin(), skip.end(), j) != skip.end()) continue;
      for (int f = 0; f + order < s.frames; ++f) count(difference(s, order, f, j).norm() * scale);
    }
  }
  if (beyond) *beyond = past;
  return counts;
}

double hellinger_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sa = 0, sb = 0;
  for (double x : a) sa += x;
  for (double x : b) sb += x;
  if (sa <= 0 || sb <= 0) return sa <= 0 && sb <= 0 ? 0.0 : 1.0;
  // sqrt(1 - Σ sqrt(p q)) = sqrt(Σ (sqrt p - sqrt q)² / 2) for normalised p and q; the second
  // form is exactly 0 for equal histograms (the first leaves rounding's 1e-7).
  double sum = 0;
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const double d =
        std::sqrt(i < a.size() ? a[i] / sa : 0.0) - std::sqrt(i < b.size() ? b[i] / sb : 0.0);
    sum += d * d;
  }
  return std::sqrt(sum / 2);
}

nlohmann::json genea_figures(const std::vector<GeneaSequence>& sequences,
                             const std::vector<int>& skip, const GeneaOptions& o) {
  std::vector<double> acc, jerk;
  int resampled = 0;
  for (const GeneaSequence& s : sequences) {
    acc.push_back(genea_average(s, 2));
    jerk.push_back(genea_average(s, 3));
    resampled += s.resampled;
  }
  double acc_sd = 0, jerk_sd = 0;
  const double acc_mean = mean_std(acc, &acc_sd), jerk_mean = mean_std(jerk, &jerk_sd);
  int64_t past_v = 0, past_a = 0;
  const std::vector<double> hv = genea_histogram(sequences, 1, skip, o, &past_v);
  const std::vector<double> ha = genea_histogram(sequences, 2, skip, o, &past_a);
  auto fraction = [](const std::vector<double>& h, int64_t past) {
    double n = static_cast<double>(past);
    for (double x : h) n += x;
    return n > 0 ? past / n : 0.0;
  };
  return {{"sequences", sequences.size()},
          {"acceleration", {{"mean", acc_mean}, {"std", acc_sd}, {"per_sequence", acc}}},
          {"jerk", {{"mean", jerk_mean}, {"std", jerk_sd}, {"per_sequence", jerk}}},
          {"velocity_histogram", hv},
          {"acceleration_histogram", ha},
          {"beyond_last_bin",
           {{"velocity", fraction(hv, past_v)}, {"acceleration", fraction(ha, past_a)}}},
          {"resampled", resampled}};
}

}  // namespace sa::eval
