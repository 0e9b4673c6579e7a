// Two people's audio as it arrives (socialagent stream): sample s of track a and of track b are
// the same instant. Producers push samples (a file played at its own pace, 16-bit PCM read from a
// pipe or standard input); the consumer waits for the samples a round needs, copies the segment
// it computes features over, and releases what no round will read again, so a conversation of
// any length holds a bounded buffer. Arrival times are kept per pushed chunk, for the latency of
// every frame.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "data/audio/audio_io.h"

namespace sa {

class LiveAudio {
 public:
  // `capacity_s`: how far ahead of the released samples a producer may run before push() waits
  // (a file read at full speed stays bounded; a live input never gets that far ahead).
  explicit LiveAudio(int sample_rate, double capacity_s = 30.0);
  ~LiveAudio();
  LiveAudio(const LiveAudio&) = delete;
  LiveAudio& operator=(const LiveAudio&) = delete;

  int sample_rate() const { return rate_; }
  // Seconds since construction: the clock of arrived_s().
  double clock_s() const;

  // Producer side (any thread).
  void push(int person, const float* samples, size_t n);
  // As push(), without waiting: a live input (the page's microphone) must never block its
  // connection nor grow the buffer. Takes what fits under the capacity and returns how many
  // samples it took (0 once the buffer is closed or the track has ended); the rest are the
  // caller's to count as dropped.
  size_t try_push(int person, const float* samples, size_t n);
  void end(int person);  // this track has no more samples

  // Blocks until both tracks hold `samples` samples (a track that has ended counts as silence up
  // to the other's length), the input has ended, or `stop` (polled every 20 ms) is true. Returns
  // the samples both hold then.
  int64_t wait_for(int64_t samples, const std::function<bool()>& stop = {});
  // Both tracks have ended: no sample beyond those held will come.
  bool ended() const;
  // The samples both tracks hold now.
  int64_t held() const;
  // Seconds since construction when sample `s` (< held()) had arrived in both tracks.
  double arrived_s(int64_t s) const;
  // Person p's samples [begin, end) as an Audio at sample_rate() (zeros past a track that ended);
  // begin must not be before the released samples.
  Audio segment(int person, int64_t begin, int64_t end) const;
  // No caller reads samples before `s` again.
  void release_before(int64_t s);
  // The first sample still kept (what release_before has let go of), for tests.
  int64_t first_kept() const;
  // The sample release_before last let go of everything before (0 before any): segment() may
  // read from it in either track (a track that ended before it reads as silence).
  int64_t released() const;

  // Producers that feed this buffer: a recording played from its first sample, at real-time
  // pace or as fast as the consumer takes it; 16-bit little-endian mono PCM from a file
  // descriptor (a named pipe, standard input) until end of file (a named pipe's end counts once
  // its writer has sent something: before that, the writer has not connected yet). Each runs on its
  // own thread, joined by the destructor (which closes the buffer first); read_pcm closes `fd` at
  // its end (standard input excepted).
  void play(int person, Audio audio, bool realtime);
  void read_pcm(int person, int fd, const std::string& name);
  // An error a producer met (empty when none): the reader stops and its track ends.
  std::string error() const;

 private:
  struct Track {
    std::deque<float> samples;  // from `first`
    int64_t first = 0, size = 0;
    bool ended = false;
    std::deque<std::pair<int64_t, double>> arrivals;  // (samples held after a push, when)
  };
  int64_t held_locked() const;

  int rate_;
  int64_t capacity_;
  std::chrono::steady_clock::time_point t0_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  Track tracks_[2];
  bool closed_ = false;
  std::string error_;
  std::vector<std::thread> producers_;
};

}  // namespace sa
