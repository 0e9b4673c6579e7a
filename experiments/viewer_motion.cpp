#include "experiments/viewer_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "core/base64.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"

namespace sa::exp {
namespace {

static_assert(std::numeric_limits<float>::is_iec559, "the viewer reads IEEE float32");

// Float32Array and Int16Array read the platform's byte order; the platforms browsers run on
// are little-endian, as are the machines that write the report.
template <typename T>
std::string packed(const std::vector<T>& v) {
  return base64(std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)));
}

}  // namespace

nlohmann::json viewer_motion(const Motion& m, const std::optional<Eigen::Vector3d>& head_axis) {
  const int J = m.joints(), T = m.translated_count();
  nlohmann::json joints = nlohmann::json::array();
  std::vector<int> index(J);  // joint -> its index in `joints` (End Sites are interleaved)
  for (int j = 0; j < J; ++j) {
    const auto& o = m.skeleton.offsets[j];
    index[j] = static_cast<int>(joints.size());
    const int parent = m.skeleton.parents[j];
    joints.push_back({{"name", m.skeleton.names[j]},
                      {"parent", parent < 0 ? -1 : index[parent]},
                      {"offset", {o.x(), o.y(), o.z()}},
                      {"end", false}});
    if (j < static_cast<int>(m.skeleton.end_sites.size()) && m.skeleton.end_sites[j]) {
      const auto& e = *m.skeleton.end_sites[j];
      joints.push_back({{"name", m.skeleton.names[j] + "_end"},
                        {"parent", index[j]},
                        {"offset", {e.x(), e.y(), e.z()}},
                        {"end", true}});
    }
  }
  // Unit quaternions as int16 (value × 32767): at most 1.5e-5 per component, under 0.1 mm at
  // the end of a 1 m limb, in half the bytes of float32 (the report loads that much faster).
  std::vector<int16_t> rotations;
  std::vector<float> root, translations;
  rotations.reserve(static_cast<size_t>(m.frames) * J * 4);
  auto q16 = [](double v) {
    return static_cast<int16_t>(std::lround(std::clamp(v, -1.0, 1.0) * kQuaternionScale));
  };
  for (const auto& q : m.rotations) {
    const Eigen::Quaterniond u = q.normalized();
    rotations.insert(rotations.end(), {q16(u.x()), q16(u.y()), q16(u.z()), q16(u.w())});
  }
  for (const auto& p : m.root_positions)
    root.insert(root.end(),
                {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  for (const auto& p : m.translations)
    translations.insert(translations.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                             static_cast<float>(p.z())});
  // Centimetres or metres: the height of the first frame's highest joint above its lowest.
  double top = 0;
  if (m.frames > 0) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : world_positions(slice_motion(m, 0, 1)))
      lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    top = hi - lo;
  }
  const Eigen::Vector3d forward = drawn_head_axis(m.skeleton, head_axis);
  return {{"fps", m.fps},
          {"frames", m.frames},
          {"scale", top > 10 ? 0.01 : 1.0},
          {"joints", joints},
          {"head", index[head_joint(m.skeleton)]},
          {"forward", {forward.x(), forward.y(), forward.z()}},
          {"rotations", packed(rotations)},
          {"root", packed(root)},
          {"translated", m.skeleton.translated},
          {"translations", T ? packed(translations) : std::string()}};
}

}  // namespace sa::exp
