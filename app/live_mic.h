// The live page's microphones (`socialagent stream --serve PORT --mic a|b`). Each person given
// --mic takes its audio from one browser page, which
//   - claims the person (POST /mic/claim?person=a: a token; a second page for the same person is
//     refused, 409, while the first holds it),
//   - sends 16-bit little-endian mono PCM at the stream's rate in small messages
//     (POST /mic/audio?person=a&token=T, the body the samples),
//   - and lets go when it closes (POST /mic/end?person=a&token=T, or no message for idle_s).
// The conversation starts when every --mic person's page has sent its first audio (what a page
// sends before that is answered and not kept: one message), so that no person's track starts
// ahead of another's; one page closing, or falling silent, ends the input, and the
// stream writes its files as on Ctrl-C. Everything a client sends is bounded: a message holds at
// most max_message_bytes (an even count); audio is taken no faster than real time (what arrives
// more than slack_s ahead of the clock is dropped and counted) nor past the stream's buffer
// (LiveAudio's capacity: dropped and counted). What the stream kept of each page is saved
// beside the run's files (mic_a.wav: what the motion was made from, to replay or `generate`
// offline). The HTTP side is app/live_server.cpp's; this is
// the bookkeeping, thread-safe, with no socket of its own.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sa {
class LiveAudio;
}

namespace sa::app {

struct MicOptions {
  int sample_rate = 16000;  // the PCM's rate: the stream's
  double slack_s = 1.0;     // how far ahead of the clock a page's audio may run
  double idle_s = 3.0;      // a page that sends nothing this long has gone
  size_t max_message_bytes = 64 * 1024;
};

// An answer to a page: a status and its body (JSON for 200, one line of text otherwise).
struct MicReply {
  int status = 200;
  std::string body;
};

// 0 for "a", 1 for "b", -1 otherwise.
int person_index(const std::string& name);

class MicInputs {
 public:
  // `people`: the persons (0, 1) whose audio comes from a page.
  explicit MicInputs(std::vector<int> people, MicOptions options = {});
  ~MicInputs();
  MicInputs(const MicInputs&) = delete;
  MicInputs& operator=(const MicInputs&) = delete;

  const std::vector<int>& people() const { return people_; }
  const MicOptions& options() const { return options_; }
  bool has(int person) const;

  MicReply claim(const std::string& person);
  MicReply audio(const std::string& person, const std::string& token, const std::string& bytes);
  MicReply end(const std::string& person, const std::string& token);

  // Every --mic person's page has claimed it; and has sent audio since.
  bool all_claimed() const;
  bool all_sending() const;
  // The conversation starts: from now on the pages' audio goes to `audio`, whose clock the
  // real-time bound counts from, and, with `record_dir`, what it keeps is spooled there
  // (.mic_a.pcm.part). detach() before `audio` goes.
  void start(LiveAudio* audio, const std::string& record_dir = "");
  void detach();
  // After detach(): the spooled audio as record_dir/mic_a.wav (mic_b.wav), 16-bit mono at the
  // stream's rate; their paths.
  std::vector<std::string> save_recordings();
  // Why the input is over (empty while it goes on): a page ended or went silent.
  std::string over() const;
  // Per person: messages, samples kept and their level (RMS, dB below full scale: a page whose
  // microphone gives silence shows as about -90), sent before the start, dropped (ahead of the
  // clock, the buffer full), refusals.
  nlohmann::json stats() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Source {
    bool claimed = false, ended = false, sending = false;
    std::string token;
    Clock::time_point last;
    int64_t messages = 0, kept = 0, before_start = 0, dropped_ahead = 0, dropped_full = 0;
    int64_t refused = 0;
    double sum_squares = 0;      // of the kept samples (full scale 1)
    std::FILE* spool = nullptr;  // the kept samples as they came, 16-bit
    std::string spool_path;
  };
  // The person's source, or a refusal (not a --mic person, a wrong token) in `reply`.
  Source* source_locked(const std::string& person, const std::string* token, MicReply& reply);

  std::vector<int> people_;
  MicOptions options_;
  mutable std::mutex mu_;
  Source sources_[2];
  LiveAudio* audio_ = nullptr;
  bool started_ = false;
  Clock::time_point start_;
  std::string over_;
  std::string record_dir_;
};

}  // namespace sa::app
