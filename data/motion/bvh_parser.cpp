// A recursive-descent BVH parser, one function per grammar rule:
//   file      := hierarchy motion
//   hierarchy := "HIERARCHY" joint("ROOT")
//   joint(kw) := kw NAME "{" offset channels? (joint("JOINT") | end_site)* "}"
//   end_site  := "End" "Site" "{" offset "}"
//   offset    := "OFFSET" NUM NUM NUM
//   channels  := "CHANNELS" INT CHANNEL*
//   motion    := "MOTION" "Frames:" INT "Frame" "Time:" NUM frame*
//   frame     := NUM{channel_count} NEWLINE
// Positions are tracked as byte offsets; line and column are computed only for errors.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "core/fs_util.h"
#include "data/motion/bvh.h"

namespace sa {

const char* bvh_channel_name(BvhChannel c) {
  static const char* names[] = {"Xposition", "Yposition", "Zposition",
                                "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

double Bvh::fps() const {
  double raw = 1.0 / frame_time;
  double snapped = std::round(raw);
  return std::abs(raw - snapped) <= 1e-4 * raw ? snapped : raw;
}

namespace {

class BvhParser {
 public:
  BvhParser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  Bvh parse_file() {
    Bvh bvh;
    parse_hierarchy(bvh);
    parse_motion(bvh);
    return bvh;
  }

 private:
  void parse_hierarchy(Bvh& bvh) {
    expect_word("HIERARCHY");
    expect_word("ROOT");
    parse_joint(bvh, -1);
    int count = 0;
    for (auto& j : bvh.joints) {
      j.first_channel = count;
      count += static_cast<int>(j.channels.size());
    }
    bvh.channel_count = count;
  }

  void parse_joint(Bvh& bvh, int parent) {
    BvhJoint joint;
    joint.parent = parent;
    joint.name = std::string(word("a joint name"));
    expect_word("{");
    expect_word("OFFSET");
    joint.offset = parse_vec3();
    int index = static_cast<int>(bvh.joints.size());
    skip_space();
    if (peek_word() == "CHANNELS") joint.channels = parse_channels();
    bvh.joints.push_back(std::move(joint));
    for (;;) {
      skip_space();
      std::string_view w = peek_word();
      if (w == "JOINT") {
        word("JOINT");
        parse_joint(bvh, index);
      } else if (w == "End") {
        bvh.joints[index].end_site = parse_end_site();
      } else if (w == "}") {
        word("}");
        return;
      } else {
        fail("'JOINT', 'End Site' or '}'", w);
      }
    }
  }

  Eigen::Vector3d parse_end_site() {
    expect_word("End");
    expect_word("Site");
    expect_word("{");
    expect_word("OFFSET");
    Eigen::Vector3d v = parse_vec3();
    expect_word("}");
    return v;
  }

  Eigen::Vector3d parse_vec3() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number();
    return v;
  }

  std::vector<BvhChannel> parse_channels() {
    expect_word("CHANNELS");
    size_t at = pos_;
    double n = number();
    if (n < 0 || n > 6 || n != std::floor(n)) {
      pos_ = at;
      fail("a channel count from 0 to 6", word("a channel count"));
    }
    std::vector<BvhChannel> channels;
    for (int i = 0; i < static_cast<int>(n); ++i) {
      skip_space();
      size_t start = pos_;
      std::string_view w = word("a channel name");
      int found = -1;
      for (int c = 0; c < 6; ++c) {
        if (w == bvh_channel_name(static_cast<BvhChannel>(c))) found = c;
      }
      if (found < 0) {
        pos_ = start;
        fail("a channel name (Xposition ... Zrotation)", w);
      }
      channels.push_back(static_cast<BvhChannel>(found));
    }
    return channels;
  }

  void parse_motion(Bvh& bvh) {
    expect_word("MOTION");
    expect_word("Frames:");
    size_t at_frames = (skip_space(), pos_);
    double frames = number();
    if (frames < 1 || frames != std::floor(frames) || frames > 1e8) {
      pos_ = at_frames;
      fail("a positive frame count", word("a frame count"));
    }
    expect_word("Frame");
    expect_word("Time:");
    size_t at_time = (skip_space(), pos_);
    double frame_time = number();
    if (!(frame_time > 0)) {
      pos_ = at_time;
      fail("a positive frame time", word("a frame time"));
    }
    bvh.frames = static_cast<int>(frames);
    bvh.frame_time = frame_time;
    const size_t n = static_cast<size_t>(bvh.frames) * bvh.channel_count;
    bvh.values.reserve(n);
    advise_huge_pages(bvh.values.data(), n * sizeof(double));
    bvh.values.resize(n);
    double* out = bvh.values.data();
    for (int f = 0; f < bvh.frames; ++f) {
      parse_frame(out, bvh.channel_count, f, bvh.frames);
      out += bvh.channel_count;
    }
    skip_space();
    if (pos_ < s_.size()) fail("the end of the file after the last frame", peek_word());
  }

  // One frame: exactly `count` numbers on one line (blank lines before it are skipped).
  void parse_frame(double* out, int count, int f, int total) {
    skip_space();
    if (pos_ >= s_.size()) {
      fail(fmt::format("frame {} of {} (the file ends after {} frames)", f + 1, total, f),
           "end of file");
    }
    for (int c = 0; c < count; ++c) {
      skip_blanks();
      if (pos_ >= s_.size() || s_[pos_] == '\n' || s_[pos_] == '\r') {
        fail(fmt::format("{} values in frame {}, got {}", count, f + 1, c),
             pos_ >= s_.size() ? "end of file" : "end of line");
      }
      out[c] = number();
    }
    skip_blanks();
    if (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r') {
      fail(fmt::format("the end of frame {} after {} values", f + 1, count), peek_word());
    }
  }

  // NUM: a finite decimal number (exponents allowed), parsed in place with from_chars.
  double number() {
    skip_space();
    const char* begin = s_.data() + pos_;
    const char* end = s_.data() + s_.size();
    if (begin < end && *begin == '+') ++begin;
    double v = 0;
    auto [ptr, ec] = std::from_chars(begin, end, v);
    bool bad_end = ptr < end && !std::isspace(static_cast<unsigned char>(*ptr));
    if (ec != std::errc() || bad_end || !std::isfinite(v)) fail("a finite number", peek_word());
    pos_ = static_cast<size_t>(ptr - s_.data());
    return v;
  }

  void skip_blanks() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }

  std::string_view peek_word() {
    skip_space();
    size_t end = pos_;
    while (end < s_.size() && !std::isspace(static_cast<unsigned char>(s_[end]))) ++end;
    return s_.substr(pos_, end - pos_);
  }

  std::string_view word(const char* what) {
    std::string_view w = peek_word();
    if (w.empty()) fail(what, "end of file");
    pos_ += w.size();
    return w;
  }

  void expect_word(std::string_view expected) {
    std::string_view w = peek_word();
    if (w != expected) fail("'" + std::string(expected) + "'", w);
    pos_ += w.size();
  }

  [[noreturn]] void fail(const std::string& expected, std::string_view found) {
    int line = 1, col = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++line;
        col = 1;
      } else if (s_[i] != '\r') {
        ++col;
      }
    }
    std::string shown = found.empty() || found == "end of file" || found == "end of line"
                            ? std::string(found.empty() ? "end of file" : found)
                            : "'" + std::string(found.substr(0, 40)) + "'";
    throw InputError(
        fmt::format("{}:{}:{}: expected {}, found {}", file_, line, col, expected, shown));
  }

  std::string_view s_;
  const std::string& file_;
  size_t pos_ = 0;
};

}  // namespace

Bvh parse_bvh(std::string_view text, const std::string& file) {
  return BvhParser(text, file).parse_file();
}

Bvh read_bvh(const std::string& path) { return parse_bvh(read_file(path), path); }

}  // namespace sa
