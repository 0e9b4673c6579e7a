#include <fmt/format.h>

#include <iterator>

#include "core/fs_util.h"
#include "data/motion/bvh.h"

namespace sa {
namespace {

void write_vec(fmt::memory_buffer& out, const Eigen::Vector3d& v) {
  fmt::format_to(std::back_inserter(out), "{:.6f} {:.6f} {:.6f}", v.x(), v.y(), v.z());
}

void write_joint(fmt::memory_buffer& out, const Bvh& bvh, int index, int depth) {
  const BvhJoint& j = bvh.joints[index];
  std::string indent(depth, '\t');
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{}{} {}\n{}{{\n{}\tOFFSET ", indent, j.parent < 0 ? "ROOT" : "JOINT", j.name,
                 indent, indent);
  write_vec(out, j.offset);
  fmt::format_to(it, "\n{}\tCHANNELS {}", indent, j.channels.size());
  for (BvhChannel c : j.channels) fmt::format_to(it, " {}", bvh_channel_name(c));
  fmt::format_to(it, "\n");
  for (int c = index + 1; c < static_cast<int>(bvh.joints.size()); ++c) {
    if (bvh.joints[c].parent == index) write_joint(out, bvh, c, depth + 1);
  }
  if (j.end_site) {
    fmt::format_to(it, "{}\tEnd Site\n{}\t{{\n{}\t\tOFFSET ", indent, indent, indent);
    write_vec(out, *j.end_site);
    fmt::format_to(it, "\n{}\t}}\n", indent);
  }
  fmt::format_to(it, "{}}}\n", indent);
}

}  // namespace

std::string format_bvh_header(const Bvh& bvh, int64_t frames) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "HIERARCHY\n");
  if (!bvh.joints.empty()) write_joint(out, bvh, 0, 0);
  fmt::format_to(it, "MOTION\nFrames: {}\nFrame Time: {:.8f}\n", frames, bvh.frame_time);
  return fmt::to_string(out);
}

std::string format_bvh_frames(const Bvh& bvh) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  for (int f = 0; f < bvh.frames; ++f) {
    const double* v = bvh.frame(f);
    for (int c = 0; c < bvh.channel_count; ++c) {
      fmt::format_to(it, c == 0 ? "{:.6f}" : " {:.6f}", v[c]);
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

std::string format_bvh(const Bvh& bvh) {
  return format_bvh_header(bvh, bvh.frames) + format_bvh_frames(bvh);
}

void write_bvh(const std::string& path, const Bvh& bvh) {
  write_file_atomic(path, format_bvh(bvh));
}

}  // namespace sa
