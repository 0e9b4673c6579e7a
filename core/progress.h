// Progress reporting for long loops: a bar with rate and ETA on a terminal, plain periodic
// lines otherwise (logs, CI).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace sa {

class Progress {
 public:
  // total: the number of units the loop will do (0 when unknown); unit: e.g. "steps".
  Progress(std::string label, int64_t total, std::string unit = "it");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Adds n finished units; `note` is shown after the counts (e.g. "loss 0.123").
  void advance(int64_t n = 1, const std::string& note = "");
  // Prints the final line; called by the destructor when not called before.
  void finish();

  int64_t done() const { return done_; }
  // One line describing the current state, as printed (for tests and logs).
  std::string status_line() const;

  // Forces terminal (bar) or plain mode regardless of stderr; for tests.
  static void force_mode(int mode);  // -1 auto, 0 plain, 1 terminal

 private:
  using Clock = std::chrono::steady_clock;
  void print(bool final_line);

  std::string label_;
  int64_t total_;
  std::string unit_;
  std::string note_;
  int64_t done_ = 0;
  bool terminal_;
  bool finished_ = false;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

// Formats seconds as "1h02m03s", "2m05s" or "4.2s".
std::string format_duration(double seconds);

}  // namespace sa
