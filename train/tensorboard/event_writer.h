// TensorBoard event files, as `train` writes them beside metrics.jsonl (train.tensorboard): the
// messages of train/tensorboard/event.proto, serialised with protobuf (Debian's
// libprotobuf-dev), in the record framing TensorBoard reads: per record the data's length
// (uint64), that length's masked CRC-32C (uint32), the data, the data's masked CRC-32C (uint32),
// all little-endian (train/tensorboard/crc32c.h). Each record is flushed as it is written, so
// TensorBoard follows a run live.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace sa::tensorboard {

class EventWriter {
 public:
  // Creates `dir` and the file events.out.tfevents.<unix seconds>.<host> in it, after removing
  // any earlier event files there (a resumed or repeated run writes its log again, whole, so the
  // folder holds one log of one run), and writes the file-version record. Throws InputError
  // naming the folder when it cannot.
  explicit EventWriter(const std::string& dir);
  ~EventWriter();
  EventWriter(const EventWriter&) = delete;
  EventWriter& operator=(const EventWriter&) = delete;

  // One event at `step` holding every (tag, value) as a scalar (float32, as TensorBoard keeps).
  void scalars(int64_t step, double wall_time,
               const std::vector<std::pair<std::string, double>>& values);
  // A text summary (TensorBoard's text plugin renders it as Markdown).
  void text(int64_t step, double wall_time, const std::string& tag, const std::string& markdown);

  const std::string& path() const { return path_; }
  int removed() const { return removed_; }  // earlier event files the constructor removed

 private:
  void record(const std::string& data);

  std::string path_;
  std::FILE* file_ = nullptr;
  int removed_ = 0;
  bool failed_ = false;
};

// Seconds since the Unix epoch, now.
double wall_time_now();

}  // namespace sa::tensorboard
