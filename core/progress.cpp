#include "core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/log.h"

namespace sa {
namespace {

int g_forced_mode = -1;
constexpr double kTerminalRefreshSeconds = 0.2;
constexpr double kPlainRefreshSeconds = 10.0;

}  // namespace

void Progress::force_mode(int mode) { g_forced_mode = mode; }

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  auto s = static_cast<int64_t>(std::llround(seconds));
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m{:02}s", s / 3600, (s % 3600) / 60, s % 60);
}

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      terminal_(g_forced_mode == -1 ? isatty(fileno(stderr)) != 0 : g_forced_mode == 1),
      start_(Clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::advance(int64_t n, const std::string& note) {
  done_ += n;
  if (!note.empty()) note_ = note;
  double since = std::chrono::duration<double>(Clock::now() - last_print_).count();
  if (since >= (terminal_ ? kTerminalRefreshSeconds : kPlainRefreshSeconds)) print(false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  print(true);
}

std::string Progress::status_line() const {
  double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  std::string counts = total_ > 0 ? fmt::format("{}/{} {}", done_, total_, unit_)
                                  : fmt::format("{} {}", done_, unit_);
  std::string eta;
  if (total_ > 0 && rate > 0 && done_ < total_) {
    eta = " eta " + format_duration((total_ - done_) / rate);
  }
  std::string line = fmt::format("{}: {} ({:.2f} {}/s, {}{})", label_, counts, rate, unit_,
                                 format_duration(elapsed), eta);
  if (!note_.empty()) line += " " + note_;
  return line;
}

void Progress::print(bool final_line) {
  last_print_ = Clock::now();
  if (!terminal_) {
    log::info("{}", status_line());
    return;
  }
  std::string bar;
  if (total_ > 0) {
    constexpr int kWidth = 24;
    int filled = static_cast<int>(kWidth * std::min<double>(1.0, double(done_) / total_));
    bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
  }
  std::fprintf(stderr, "\r\033[K%s%s%s", bar.c_str(), status_line().c_str(),
               final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace sa
