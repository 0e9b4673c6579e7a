#include "data/audio/live_audio.h"

#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace sa {

LiveAudio::LiveAudio(int sample_rate, double capacity_s)
    : rate_(sample_rate),
      capacity_(std::max<int64_t>(1, static_cast<int64_t>(capacity_s * sample_rate))),
      t0_(std::chrono::steady_clock::now()) {}

LiveAudio::~LiveAudio() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : producers_) t.join();
}

double LiveAudio::clock_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void LiveAudio::push(int person, const float* samples, size_t n) {
  std::unique_lock<std::mutex> lock(mu_);
  Track& t = tracks_[person];
  // Far enough ahead of what the consumer has let go of: wait for it (files read at full speed).
  changed_.wait(lock, [&] { return closed_ || t.size - t.first < capacity_; });
  if (closed_ || t.ended) return;
  t.samples.insert(t.samples.end(), samples, samples + n);
  t.size += static_cast<int64_t>(n);
  t.arrivals.emplace_back(t.size, clock_s());
  lock.unlock();
  changed_.notify_all();
}

size_t LiveAudio::try_push(int person, const float* samples, size_t n) {
  size_t take = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    Track& t = tracks_[person];
    if (closed_ || t.ended) return 0;
    const int64_t room = capacity_ - (t.size - t.first);
    take = static_cast<size_t>(std::clamp<int64_t>(room, 0, static_cast<int64_t>(n)));
    if (take == 0) return 0;
    t.samples.insert(t.samples.end(), samples, samples + take);
    t.size += static_cast<int64_t>(take);
    t.arrivals.emplace_back(t.size, clock_s());
  }
  changed_.notify_all();
  return take;
}

void LiveAudio::end(int person) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    Track& t = tracks_[person];
    if (t.ended) return;
    t.ended = true;
    t.arrivals.emplace_back(t.size, clock_s());
  }
  changed_.notify_all();
}

int64_t LiveAudio::held_locked() const {
  // A track that has ended is silence from its end on: the other one's length decides.
  const Track &a = tracks_[0], &b = tracks_[1];
  if (a.ended && b.ended) return std::max(a.size, b.size);
  if (a.ended) return b.size;
  if (b.ended) return a.size;
  return std::min(a.size, b.size);
}

int64_t LiveAudio::held() const {
  std::lock_guard<std::mutex> lock(mu_);
  return held_locked();
}

bool LiveAudio::ended() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tracks_[0].ended && tracks_[1].ended;
}

int64_t LiveAudio::wait_for(int64_t samples, const std::function<bool()>& stop) {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    const int64_t h = held_locked();
    if (h >= samples || (tracks_[0].ended && tracks_[1].ended) || closed_) return h;
    if (stop) {
      lock.unlock();
      if (stop()) return held();
      lock.lock();
      changed_.wait_for(lock, std::chrono::milliseconds(20));
    } else {
      changed_.wait(lock);
    }
  }
}

double LiveAudio::arrived_s(int64_t s) const {
  std::lock_guard<std::mutex> lock(mu_);
  double at = 0;
  for (const Track& t : tracks_) {
    // The first push after which the track held sample s; past an ended track's end, its end.
    auto it = std::upper_bound(t.arrivals.begin(), t.arrivals.end(), s,
                               [](int64_t v, const auto& a) { return v < a.first; });
    if (it != t.arrivals.end())
      at = std::max(at, it->second);
    else if (!t.arrivals.empty())
      at = std::max(at, t.arrivals.back().second);
  }
  return at;
}

Audio LiveAudio::segment(int person, int64_t begin, int64_t end) const {
  std::lock_guard<std::mutex> lock(mu_);
  const Track& t = tracks_[person];
  if (begin < t.first)
    throw std::logic_error(
        fmt::format("live audio: sample {} was released (kept from {})", begin, t.first));
  Audio out;
  out.sample_rate = rate_;
  out.samples.assign(static_cast<size_t>(std::max<int64_t>(0, end - begin)), 0.0f);
  const int64_t stop = std::min(end, t.size);
  for (int64_t s = begin; s < stop; ++s) out.samples[s - begin] = t.samples[s - t.first];
  return out;
}

void LiveAudio::release_before(int64_t s) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (Track& t : tracks_) {
      const int64_t drop = std::clamp<int64_t>(s - t.first, 0, t.size - t.first);
      t.samples.erase(t.samples.begin(), t.samples.begin() + drop);
      t.first += drop;
      // Keep the record that covers the first kept sample, drop those before it.
      while (t.arrivals.size() > 1 && t.arrivals.front().first <= t.first) t.arrivals.pop_front();
    }
  }
  changed_.notify_all();
}

int64_t LiveAudio::first_kept() const {
  std::lock_guard<std::mutex> lock(mu_);
  return std::min(tracks_[0].first, tracks_[1].first);
}

int64_t LiveAudio::released() const {
  std::lock_guard<std::mutex> lock(mu_);
  return std::max(tracks_[0].first, tracks_[1].first);
}

std::string LiveAudio::error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

void LiveAudio::play(int person, Audio audio, bool realtime) {
  producers_.emplace_back([this, person, audio = std::move(audio), realtime] {
    const size_t chunk = std::max(1, rate_ / 100);  // 10 ms
    const auto start = std::chrono::steady_clock::now();
    for (size_t i = 0; i < audio.samples.size(); i += chunk) {
      const size_t n = std::min(chunk, audio.samples.size() - i);
      if (realtime) {
        const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(double(i + n) / rate_));
        // Sleep in short steps so that closing the buffer is not held up by a long file.
        while (std::chrono::steady_clock::now() < due) {
          {
            std::lock_guard<std::mutex> lock(mu_);
            if (closed_) return;
          }
          std::this_thread::sleep_until(
              std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
        }
      }
      push(person, audio.samples.data() + i, n);
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (closed_) return;
      }
    }
    end(person);
  });
}

void LiveAudio::read_pcm(int person, int fd, const std::string& name) {
  producers_.emplace_back([this, person, fd, name] {
    std::vector<unsigned char> bytes(8192);
    std::vector<float> samples;
    size_t carry = 0;  // an odd byte left from the last read
    // A named pipe opened before its writer: reads say "end" until one connects.
    struct stat st {};
    const bool fifo = ::fstat(fd, &st) == 0 && S_ISFIFO(st.st_mode);
    bool got_any = false;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (closed_) break;
      }
      pollfd p{fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, 50);
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) continue;
      const ssize_t n = ready < 0 ? -1 : ::read(fd, bytes.data() + carry, bytes.size() - carry);
      if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
      if (n == 0 && fifo && !got_any) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      if (n < 0) {
        std::lock_guard<std::mutex> lock(mu_);
        error_ = fmt::format("{}: read failed: {}", name, std::strerror(errno));
        break;
      }
      if (n == 0) {
        if (carry) {
          std::lock_guard<std::mutex> lock(mu_);
          error_ = fmt::format("{}: ended in the middle of a 16-bit sample (1 byte dropped)", name);
        }
        break;
      }
      got_any = true;
      const size_t have = carry + static_cast<size_t>(n);
      samples.resize(have / 2);
      for (size_t k = 0; k < have / 2; ++k) {
        const auto v = static_cast<int16_t>(bytes[2 * k] | (bytes[2 * k + 1] << 8));
        samples[k] = v / 32768.0f;
      }
      carry = have % 2;
      if (carry) bytes[0] = bytes[have - 1];
      push(person, samples.data(), samples.size());
    }
    if (fd != STDIN_FILENO) ::close(fd);
    end(person);
  });
}

}  // namespace sa
