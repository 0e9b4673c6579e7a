#include "train/tensorboard/event_writer.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "core/log.h"
#include "train/tensorboard/crc32c.h"
#include "train/tensorboard/event.pb.h"

namespace sa::tensorboard {
namespace {

namespace fs = std::filesystem;

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0 || !name[0]) return "localhost";
  std::string s(name);
  for (char& c : s)
    if (c == '/' || c == ' ') c = '_';
  return s;
}

void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

}  // namespace

double wall_time_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

EventWriter::EventWriter(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the TensorBoard folder: {}", dir, ec.message()));
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind("events.out.tfevents.", 0) == 0) {
      fs::remove(e.path(), ec);
      ++removed_;
    }
  }
  const double now = wall_time_now();
  path_ = fmt::format("{}/events.out.tfevents.{}.{}", dir, static_cast<int64_t>(now), host_name());
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw InputError(fmt::format("{}: cannot write: {}", path_, std::strerror(errno)));
  Event e;
  e.set_wall_time(now);
  e.set_file_version("brain.Event:2");
  record(e.SerializeAsString());
}

EventWriter::~EventWriter() {
  if (file_) std::fclose(file_);
}

void EventWriter::scalars(int64_t step, double wall_time,
                          const std::vector<std::pair<std::string, double>>& values) {
  Event e;
  e.set_wall_time(wall_time);
  e.set_step(step);
  for (const auto& [tag, v] : values) {
    Summary::Value* s = e.mutable_summary()->add_value();
    s->set_tag(tag);
    s->set_simple_value(static_cast<float>(v));
  }
  record(e.SerializeAsString());
}

void EventWriter::text(int64_t step, double wall_time, const std::string& tag,
                       const std::string& markdown) {
  Event e;
  e.set_wall_time(wall_time);
  e.set_step(step);
  Summary::Value* s = e.mutable_summary()->add_value();
  s->set_tag(tag);
  s->mutable_metadata()->mutable_plugin_data()->set_plugin_name("text");
  TensorProto* t = s->mutable_tensor();
  t->set_dtype(7);            // DT_STRING
  t->mutable_tensor_shape();  // no dimensions: one string
  t->add_string_val(markdown);
  record(e.SerializeAsString());
}

void EventWriter::record(const std::string& data) {
  if (failed_) return;
  std::string header;
  put_le(header, data.size(), 8);
  std::string out = header;
  put_le(out, masked_crc32c(header), 4);
  out += data;
  put_le(out, masked_crc32c(data), 4);
  if (std::fwrite(out.data(), 1, out.size(), file_) != out.size() || std::fflush(file_) != 0) {
    // The log is a side channel: training goes on, once warned.
    log::warn("{}: cannot write ({}); no more TensorBoard events for this run", path_,
              std::strerror(errno));
    failed_ = true;
  }
}

}  // namespace sa::tensorboard
