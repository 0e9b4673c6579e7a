#include "app/stream_recorder.h"

#include <fmt/format.h>

#include "core/errors.h"
#include "data/motion/bvh.h"
#include "data/motion/rotations.h"

namespace sa::app {

nlohmann::json frame_json(const GeneratedDyad& d, int64_t f, double fps, double latency) {
  nlohmann::json j = {{"frame", f}, {"time_s", f / fps}, {"latency_s", latency}};
  const int k = static_cast<int>(f - d.first_frame);
  for (int p = 0; p < 2; ++p) {
    const Motion& m = d.motion[p];
    const Eigen::Vector3d& r = m.root_positions[k];
    nlohmann::json rot = nlohmann::json::array();
    for (int joint = 0; joint < m.joints(); ++joint) {
      const Eigen::Quaterniond& q = m.rot(k, joint);
      rot.push_back({q.x(), q.y(), q.z(), q.w()});
    }
    nlohmann::json person = {{"root", {r.x(), r.y(), r.z()}}, {"rotations", rot}};
    if (m.translated_count() > 0) {
      nlohmann::json t = nlohmann::json::array();
      for (int s = 0; s < m.translated_count(); ++s) {
        const Eigen::Vector3d& v = m.translation(k, s);
        t.push_back({v.x(), v.y(), v.z()});
      }
      person["translations"] = t;
    }
    j[p ? "b" : "a"] = person;
  }
  return j;
}

StreamRecorder::StreamRecorder(const std::string& out, const FeatureRig& rig,
                               const std::string& rotation_order)
    : rig_(rig), order_(rotation_order), spool_(out) {}

void StreamRecorder::add_frames(const GeneratedDyad& d, int64_t first, int64_t count) {
  const EulerOrder order = parse_euler_order(order_);
  Bvh bvh[2];
  for (int p = 0; p < 2; ++p) {
    const Motion slice =
        slice_motion(d.motion[p], static_cast<int>(first - d.first_frame), static_cast<int>(count));
    bvh[p] = motion_to_bvh(unfold_motion(slice, rig_), order, &angles_[p]);
  }
  spool_.add_frames(bvh[0], bvh[1]);
}

void StreamRecorder::add_round(const nlohmann::json& round) { spool_.add_round(round); }

int64_t StreamRecorder::finish() {
  if (spool_.frames() == 0)
    throw InputError("stream: no frame was made (the input ended before the first hop's audio)");
  return spool_.finish();
}

}  // namespace sa::app
