#include "scene/conversation.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

std::FILE* open_part(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(fmt::format("{}: cannot write", path));
  return f;
}

void put(std::FILE* f, const std::string& text, const std::string& path) {
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size())
    throw InputError(fmt::format("{}: write failed (disk full?)", path));
}

std::string rounds_text(const std::vector<nlohmann::json>& rounds) {
  std::string text;
  for (const auto& r : rounds) text += r.dump() + "\n";
  return text;
}

// `header` (its frame count set to `frames`) then the spooled frame lines of `part`, into `path`.
void join_part(const std::string& path, std::string header, int64_t frames,
               const std::string& part) {
  const std::string zero = "Frames: 0\n";
  const size_t at = header.rfind(zero);
  if (at != std::string::npos) header.replace(at, zero.size(), fmt::format("Frames: {}\n", frames));
  write_atomic_with(path, [&](const std::string& tmp) {
    std::FILE* dst = open_part(tmp);
    std::FILE* src = std::fopen(part.c_str(), "rb");
    if (!src) {
      std::fclose(dst);
      throw InputError(fmt::format("{}: cannot read", part));
    }
    bool ok = std::fwrite(header.data(), 1, header.size(), dst) == header.size();
    char buf[1 << 16];
    for (size_t n; ok && (n = std::fread(buf, 1, sizeof buf, src)) > 0;)
      ok = std::fwrite(buf, 1, n, dst) == n;
    std::fclose(src);
    if (std::fclose(dst) != 0 || !ok)
      throw InputError(fmt::format("{}: write failed (disk full?)", tmp));
  });
}

}  // namespace

std::string conversation_bvh_path(const std::string& dir, int person, bool raw) {
  return fmt::format("{}/{}person_{}.bvh", dir, raw ? "raw/" : "", person ? "b" : "a");
}
std::string conversation_signals_path(const std::string& dir) { return dir + "/signals.json"; }
std::string conversation_rounds_path(const std::string& dir) { return dir + "/rounds.jsonl"; }

void write_conversation_signals(const std::string& dir, const nlohmann::json& signals) {
  fs::create_directories(dir);
  write_file_atomic(conversation_signals_path(dir), signals.dump(2) + "\n");
}

void write_conversation(const std::string& dir, const Conversation& c) {
  fs::create_directories(dir);
  for (int p = 0; p < 2; ++p) write_bvh(conversation_bvh_path(dir, p), c.person[p]);
  if (c.raw[0].frames > 0 || c.raw[1].frames > 0) {
    fs::create_directories(dir + "/raw");
    for (int p = 0; p < 2; ++p) write_bvh(conversation_bvh_path(dir, p, true), c.raw[p]);
  }
  if (!c.signals.is_null()) write_conversation_signals(dir, c.signals);
  write_file_atomic(conversation_rounds_path(dir), rounds_text(c.rounds));
}

nlohmann::json read_conversation_signals(const std::string& dir) {
  const std::string path = conversation_signals_path(dir);
  if (!fs::is_regular_file(path)) return nullptr;
  return read_json_file(path);
}

std::vector<nlohmann::json> read_conversation_rounds(const std::string& dir) {
  const std::string path = conversation_rounds_path(dir);
  std::vector<nlohmann::json> rounds;
  if (!fs::is_regular_file(path)) return rounds;
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      rounds.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}:{}: {}", path, n, e.what()));
    }
  }
  return rounds;
}

bool has_raw_conversation(const std::string& dir) {
  return fs::is_regular_file(conversation_bvh_path(dir, 0, true)) &&
         fs::is_regular_file(conversation_bvh_path(dir, 1, true));
}

Conversation read_conversation(const std::string& dir, ConversationParts parts) {
  Conversation c;
  for (int p = 0; p < 2 && parts.motion; ++p) {
    const std::string path = conversation_bvh_path(dir, p);
    if (!fs::is_regular_file(path)) throw InputError(fmt::format("{}: missing", path));
    c.person[p] = read_bvh(path);
  }
  if (parts.raw && has_raw_conversation(dir))
    for (int p = 0; p < 2; ++p) c.raw[p] = read_bvh(conversation_bvh_path(dir, p, true));
  c.signals = read_conversation_signals(dir);
  c.rounds = read_conversation_rounds(dir);
  return c;
}

std::optional<Eigen::Vector3d> steered_head_axis(const nlohmann::json& signals,
                                                 const std::string& path) {
  if (!signals.is_object()) return std::nullopt;
  const auto it = signals.find("head_axis");
  if (it == signals.end()) return std::nullopt;
  if (!it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() ||
      !(*it)[2].is_number())
    throw InputError(fmt::format("{}: head_axis must be [x, y, z], not {}", path, it->dump()));
  const Eigen::Vector3d a((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>());
  if (!(a.norm() > 1e-9) || !a.allFinite())
    throw InputError(fmt::format("{}: head_axis {} is not a direction", path, it->dump()));
  return a;
}

ConversationSpool::ConversationSpool(const std::string& dir) : dir_(dir) {
  fs::create_directories(dir);
  for (int p = 0; p < 2; ++p) {
    frames_path_[p] = fmt::format("{}/.person_{}.bvh.frames", dir, p ? "b" : "a");
    frames_[p] = open_part(frames_path_[p]);
  }
  rounds_path_ = dir + "/.rounds.jsonl.part";
  rounds_ = open_part(rounds_path_);
}

ConversationSpool::~ConversationSpool() {
  for (std::FILE*& f : frames_)
    if (f) std::fclose(f);
  if (rounds_) std::fclose(rounds_);
  std::error_code ec;
  for (const std::string& p : frames_path_) fs::remove(p, ec);
  fs::remove(rounds_path_, ec);
}

void ConversationSpool::add_frames(const Bvh& a, const Bvh& b) {
  if (a.frames != b.frames)
    throw InputError(
        fmt::format("{}: {} frames of person a beside {} of person b", dir_, a.frames, b.frames));
  const Bvh* people[2] = {&a, &b};
  for (int p = 0; p < 2; ++p) {
    if (header_[p].empty()) header_[p] = format_bvh_header(*people[p], 0);
    put(frames_[p], format_bvh_frames(*people[p]), frames_path_[p]);
  }
  written_ += a.frames;
}

void ConversationSpool::add_round(const nlohmann::json& round) {
  put(rounds_, round.dump() + "\n", rounds_path_);
}

int64_t ConversationSpool::finish() {
  if (written_ == 0) throw InputError(fmt::format("{}: no frame was written", dir_));
  for (int p = 0; p < 2; ++p) {
    std::fclose(frames_[p]);
    frames_[p] = nullptr;
    join_part(conversation_bvh_path(dir_, p), header_[p], written_, frames_path_[p]);
    fs::remove(frames_path_[p]);
  }
  std::fclose(rounds_);
  rounds_ = nullptr;
  fs::rename(rounds_path_, conversation_rounds_path(dir_));
  return written_;
}

}  // namespace sa
