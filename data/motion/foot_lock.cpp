#include "data/motion/foot_lock.h"

#include <algorithm>
#include <cmath>

#include "core/smoothing.h"

namespace sa {
namespace {

// [frames][feet] world positions of the joints `feet`.
std::vector<std::vector<Eigen::Vector3d>> foot_positions(const Motion& motion,
                                                         const std::vector<int>& feet) {
  const std::vector<Eigen::Vector3d> pos = world_positions(motion);
  const int J = motion.joints();
  std::vector<std::vector<Eigen::Vector3d>> out(motion.frames);
  for (int f = 0; f < motion.frames; ++f)
    for (int j : feet) out[f].push_back(pos[size_t(f) * J + j]);
  return out;
}

Eigen::Vector2d floor_of(const Eigen::Vector3d& p) { return {p.x(), p.z()}; }

// The mean horizontal speed of the planted feet (m/s).
double planted_slide(const std::vector<std::vector<Eigen::Vector3d>>& pos,
                     const std::vector<std::vector<bool>>& planted, double fps) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < planted.size(); ++i)
    for (size_t f = 1; f < pos.size(); ++f)
      if (planted[i][f] && planted[i][f - 1]) {
        sum += (floor_of(pos[f][i]) - floor_of(pos[f - 1][i])).norm() * fps;
        ++n;
      }
  return n ? sum / n : 0.0;
}

// [feet][frames] whether each foot of `pos` ([frames][feet], at `fps`) is planted.
std::vector<std::vector<bool>> planted_at(const std::vector<std::vector<Eigen::Vector3d>>& pos,
                                          size_t feet, double fps, const FootLockOptions& o) {
  const int F = static_cast<int>(pos.size());
  std::vector<std::vector<bool>> out(feet, std::vector<bool>(F, false));
  for (size_t i = 0; i < feet; ++i) {
    double lowest = 1e300;
    for (int f = 0; f < F; ++f) lowest = std::min(lowest, pos[f][i].y());
    for (int f = 0; f < F; ++f) {
      // The speed over the frames either side (one side at the ends).
      const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
      const double speed =
          b > a ? (floor_of(pos[b][i]) - floor_of(pos[a][i])).norm() * fps / (b - a) : 0.0;
      out[i][f] = speed < o.speed && pos[f][i].y() < lowest + o.height;
    }
  }
  return out;
}

}  // namespace

std::vector<std::vector<bool>> planted_feet(const Motion& motion, const std::vector<int>& feet,
                                            const FootLockOptions& o) {
  return planted_at(foot_positions(motion, feet), feet.size(), motion.fps, o);
}

FootLockReport lock_planted_feet(Motion& motion, const std::vector<int>& feet,
                                 const FootLockOptions& o) {
  const auto pos = foot_positions(motion, feet);
  const auto planted = planted_at(pos, feet.size(), motion.fps, o);
  FootLockReport r;
  r.slide_before = planted_slide(pos, planted, motion.fps);
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  std::vector<double> shift_x(motion.frames), shift_z(motion.frames);
  std::vector<Eigen::Vector2d> place(feet.size(), Eigen::Vector2d::Zero());
  for (int f = 0; f < motion.frames; ++f) {
    Eigen::Vector2d error = Eigen::Vector2d::Zero();
    int held = 0;
    bool any = false;
    for (size_t i = 0; i < feet.size(); ++i) {
      any = any || planted[i][f];
      if (planted[i][f] && f > 0 && planted[i][f - 1]) {
        error += place[i] - (floor_of(pos[f][i]) + shift);
        ++held;
      }
    }
    if (held) shift += error / held;
    // A foot that lands here keeps the place it lands on, with this frame's shift.
    for (size_t i = 0; i < feet.size(); ++i)
      if (planted[i][f] && (f == 0 || !planted[i][f - 1])) place[i] = floor_of(pos[f][i]) + shift;
    r.frames_planted += any;
    shift_x[f] = shift.x();
    shift_z[f] = shift.y();
  }
  if (o.smooth_s > 0) {
    shift_x = gaussian_smooth(shift_x, o.smooth_s * motion.fps);
    shift_z = gaussian_smooth(shift_z, o.smooth_s * motion.fps);
  }
  for (int f = 0; f < motion.frames; ++f) {
    r.max_shift = std::max(r.max_shift, std::hypot(shift_x[f], shift_z[f]));
    motion.root_positions[f].x() += shift_x[f];
    motion.root_positions[f].z() += shift_z[f];
  }
  r.slide_after = planted_slide(foot_positions(motion, feet), planted, motion.fps);
  return r;
}

}  // namespace sa
