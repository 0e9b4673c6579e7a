#include "app/stream_recorder.h"

#include <fmt/format.h>

#include <filesystem>

#include "core/errors.h"
#include "core/fs_util.h"
#include "data/motion/bvh.h"
#include "data/motion/rotations.h"

namespace sa::app {
namespace {

std::FILE* open_part(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(fmt::format("{}: cannot write", path));
  return f;
}

void put(std::FILE* f, const std::string& text, const std::string& path) {
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size())
    throw InputError(fmt::format("{}: write failed (disk full?)", path));
}

}  // namespace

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
    : out_(out), rig_(rig), order_(rotation_order) {
  std::filesystem::create_directories(out);
  for (int p = 0; p < 2; ++p) {
    frames_path_[p] = fmt::format("{}/.person_{}.bvh.frames", out, p ? "b" : "a");
    frames_[p] = open_part(frames_path_[p]);
  }
  rounds_path_ = out + "/.rounds.jsonl.part";
  rounds_ = open_part(rounds_path_);
}

StreamRecorder::~StreamRecorder() {
  for (std::FILE*& f : frames_)
    if (f) std::fclose(f);
  if (rounds_) std::fclose(rounds_);
  std::error_code ec;
  for (const std::string& p : frames_path_) std::filesystem::remove(p, ec);
  std::filesystem::remove(rounds_path_, ec);
}

void StreamRecorder::add_frames(const GeneratedDyad& d, int64_t first, int64_t count) {
  const EulerOrder order = parse_euler_order(order_);
  for (int p = 0; p < 2; ++p) {
    const Motion slice =
        slice_motion(d.motion[p], static_cast<int>(first - d.first_frame), static_cast<int>(count));
    const Bvh bvh = motion_to_bvh(unfold_motion(slice, rig_), order, &angles_[p]);
    if (header_[p].empty()) header_[p] = format_bvh_header(bvh, 0);
    put(frames_[p], format_bvh_frames(bvh), frames_path_[p]);
  }
  written_ += count;
}

void StreamRecorder::add_round(const nlohmann::json& round) {
  put(rounds_, round.dump() + "\n", rounds_path_);
}

int64_t StreamRecorder::finish() {
  if (written_ == 0)
    throw InputError("stream: no frame was made (the input ended before the first hop's audio)");
  for (int p = 0; p < 2; ++p) {
    std::fclose(frames_[p]);
    frames_[p] = nullptr;
    // The header again with the frame count, then the frames as spooled.
    std::string header = header_[p];
    const std::string zero = "Frames: 0\n";
    const size_t at = header.rfind(zero);
    if (at != std::string::npos)
      header.replace(at, zero.size(), fmt::format("Frames: {}\n", written_));
    const std::string path = fmt::format("{}/person_{}.bvh", out_, p ? "b" : "a");
    write_atomic_with(path, [&](const std::string& tmp) {
      std::FILE* dst = open_part(tmp);
      std::FILE* src = std::fopen(frames_path_[p].c_str(), "rb");
      if (!src) {
        std::fclose(dst);
        throw InputError(fmt::format("{}: cannot read", frames_path_[p]));
      }
      bool ok = std::fwrite(header.data(), 1, header.size(), dst) == header.size();
      char buf[1 << 16];
      for (size_t n; ok && (n = std::fread(buf, 1, sizeof buf, src)) > 0;)
        ok = std::fwrite(buf, 1, n, dst) == n;
      std::fclose(src);
      if (std::fclose(dst) != 0 || !ok)
        throw InputError(fmt::format("{}: write failed (disk full?)", tmp));
    });
    std::filesystem::remove(frames_path_[p]);
  }
  std::fclose(rounds_);
  rounds_ = nullptr;
  std::filesystem::rename(rounds_path_, out_ + "/rounds.jsonl");
  return written_;
}

}  // namespace sa::app
