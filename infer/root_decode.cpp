#include "infer/root_decode.h"

#include <stdexcept>
#include <vector>

namespace sa {
namespace {

constexpr int kDriftTail = 15;  // drift: the last frames whose mean offset the path reaches

// 0 at u = 0 and 1 at u >= 1, with zero slope and curvature at both ends.
double smootherstep(double u) {
  u = std::min(1.0, u);
  return u * u * u * (10 + u * (6 * u - 15));
}

// Solves the tridiagonal system (lower a, diagonal b, upper c) x = d in place of d.
void thomas(std::vector<double> a, std::vector<double> b, std::vector<double> c,
            std::vector<double>& d) {
  const size_t n = d.size();
  for (size_t i = 1; i < n; ++i) {
    double m = a[i] / b[i - 1];
    b[i] -= m * c[i - 1];
    d[i] -= m * d[i - 1];
  }
  d[n - 1] /= b[n - 1];
  for (size_t i = n - 1; i-- > 0;) d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
}

}  // namespace

void decode_root(FeatureMatrix& f, int joints, RootDecode mode, double blend, int known, int ease) {
  if (mode == RootDecode::kPosition) return;
  const int K = static_cast<int>(f.rows()), P = 3 * joints, V = P + 3;
  if (K == 0) return;
  // The frame the integrated displacement starts from: the last known one, else the first.
  const int anchor = known > 0 ? std::min(known, K) - 1 : 0;
  if (mode == RootDecode::kVelocity) {
    for (int k = anchor + 1; k < K; ++k)
      for (int a = 0; a < 3; ++a) f(k, P + a) = f(k - 1, P + a) + f(k, V + a);
    return;
  }
  if (mode == RootDecode::kDrift) {
    // The displacement integrated from the anchor, plus one correction per axis toward the
    // absolute channel: its mean offset over the window's last frames, eased in over all the
    // new frames (a smootherstep from the anchor: zero value, slope and curvature there).
    if (anchor + 1 >= K) return;
    const int tail = std::min(kDriftTail, K - anchor - 1);
    for (int a = 0; a < 3; ++a) {
      std::vector<double> path(K, 0);
      for (int k = 0; k <= anchor; ++k) path[k] = f(k, P + a);
      for (int k = anchor + 1; k < K; ++k) path[k] = path[k - 1] + f(k, V + a);
      double offset = 0;
      for (int k = K - tail; k < K; ++k) offset += f(k, P + a) - path[k];
      offset /= tail;
      const int span = K - 1 - anchor;
      for (int k = anchor + 1; k < K; ++k) {
        f(k, P + a) =
            static_cast<float>(path[k] + smootherstep(double(k - anchor) / span) * offset);
      }
    }
    return;
  }
  for (int a = 0; a < 3; ++a) {
    // Normal equations: (W + L^T L) p = W position + L^T displacement, L the difference operator.
    std::vector<double> lo(K, 0), di(K, 0), up(K, 0), rhs(K, 0);
    for (int k = 0; k < K; ++k) {
      const double w = k < known ? 1e4 : blend;
      di[k] = w;
      rhs[k] = w * f(k, P + a);
    }
    for (int k = 1; k < K; ++k) {  // the term (p_k - p_{k-1} - v_k)^2
      const double v = f(k, V + a);
      di[k] += 1, di[k - 1] += 1;
      lo[k] -= 1, up[k - 1] -= 1;
      rhs[k] += v, rhs[k - 1] -= v;
    }
    thomas(lo, di, up, rhs);
    // After known frames the solution bends away from the displacement integrated from the
    // last known frame at once (the pinned frames make its correction start with a slope: a
    // velocity kink at every join). The correction eases in instead, with zero value, slope
    // and curvature at the last known frame (a smootherstep over `ease` frames), so the path
    // leaves the known one at the displacement's velocity and acceleration.
    if (known > 0 && known < K && ease > 0) {
      double path = f(known - 1, P + a);
      for (int k = known; k < K; ++k) {
        path += f(k, V + a);
        rhs[k] = path + smootherstep(double(k - known + 1) / ease) * (rhs[k] - path);
      }
    }
    for (int k = 0; k < K; ++k) f(k, P + a) = static_cast<float>(rhs[k]);
  }
}

}  // namespace sa
