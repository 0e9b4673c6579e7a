// BVH files as they are written: the joint hierarchy with each joint's channels, and the
// frames' channel values. data/motion/motion.h turns this into the pipeline's Motion.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sa {

enum class BvhChannel : uint8_t { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

// "Xposition", "Zrotation"...
const char* bvh_channel_name(BvhChannel c);

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into Bvh::joints, -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::optional<Eigen::Vector3d> end_site;  // the End Site's offset, when the joint has one
  int first_channel = 0;                    // index of its first value in a frame
};

struct Bvh {
  std::vector<BvhJoint> joints;  // depth-first, as in the file; parents come before children
  double frame_time = 1.0 / 30.0;
  int frames = 0;
  int channel_count = 0;
  std::vector<double> values;  // [frames, channel_count] row-major, degrees and length units

  // 1 / frame_time, snapped to the nearest integer rate when within 0.01% of it (files
  // round the frame time: 0.008333 means 120 fps).
  double fps() const;
  const double* frame(int f) const {
    return values.data() + static_cast<size_t>(f) * channel_count;
  }
};

// Parses BVH text; `file` names the source in errors, which are InputError with
// "file:line:col: expected ..., found ...". Any hierarchy depth, channel order, LF or CRLF.
Bvh parse_bvh(std::string_view text, const std::string& file = "<memory>");
Bvh read_bvh(const std::string& path);

// BVH text that Blender and MotionBuilder import (tabs, 6 decimals).
std::string format_bvh(const Bvh& bvh);
// Its two parts, for a writer that appends frames as they come (socialagent stream): the
// hierarchy and MOTION lines for `frames` frames, and the frame lines alone.
std::string format_bvh_header(const Bvh& bvh, int64_t frames);
std::string format_bvh_frames(const Bvh& bvh);
// Writes atomically (temporary file + rename).
void write_bvh(const std::string& path, const Bvh& bvh);

}  // namespace sa
