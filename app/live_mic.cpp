#include "app/live_mic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/errors.h"
#include "data/audio/audio_io.h"
#include "data/audio/live_audio.h"

namespace sa::app {
namespace {

const char* kNames[2] = {"a", "b"};

std::string new_token() {
  std::random_device rd;
  std::uniform_int_distribution<uint64_t> d;
  return fmt::format("{:016x}{:016x}", d(rd), d(rd));
}

MicReply refuse(int status, std::string line) { return {status, std::move(line) + "\n"}; }

}  // namespace

int person_index(const std::string& name) {
  if (name == "a") return 0;
  if (name == "b") return 1;
  return -1;
}

MicInputs::MicInputs(std::vector<int> people, MicOptions options)
    : people_(std::move(people)), options_(options) {}

MicInputs::~MicInputs() {
  for (Source& s : sources_)
    if (s.spool) {
      std::fclose(s.spool);
      std::remove(s.spool_path.c_str());
    }
}

bool MicInputs::has(int person) const {
  return std::find(people_.begin(), people_.end(), person) != people_.end();
}

MicInputs::Source* MicInputs::source_locked(const std::string& person, const std::string* token,
                                            MicReply& reply) {
  const int p = person_index(person);
  if (p < 0) {
    reply = refuse(400, fmt::format("stream --mic: person '{}' is not a or b", person));
    return nullptr;
  }
  if (!has(p)) {
    reply = refuse(404, fmt::format("stream --mic: person {} does not take a microphone (the "
                                    "stream was started without --mic {})",
                                    person, person));
    return nullptr;
  }
  Source& s = sources_[p];
  if (token && (!s.claimed || *token != s.token)) {
    ++s.refused;
    reply = refuse(403, fmt::format("stream --mic: not person {}'s page (its token is not this "
                                    "one: claim the person first)",
                                    person));
    return nullptr;
  }
  return &s;
}

MicReply MicInputs::claim(const std::string& person) {
  std::lock_guard<std::mutex> lock(mu_);
  MicReply reply;
  Source* s = source_locked(person, nullptr, reply);
  if (!s) return reply;
  const auto now = Clock::now();
  // Before the start, a page that has gone quiet (a reload that sent no end) gives way.
  const bool gone = !started_ && s->claimed &&
                    std::chrono::duration<double>(now - s->last).count() > options_.idle_s;
  if (s->claimed && !gone) {
    ++s->refused;
    return refuse(409, fmt::format("stream --mic: person {}'s microphone is taken by another "
                                   "page; one page per person",
                                   person));
  }
  if (started_ && s->ended)
    return refuse(409, fmt::format("stream --mic: person {}'s microphone has ended", person));
  s->claimed = true;
  s->sending = false;
  s->token = new_token();
  s->last = now;
  return {200, nlohmann::json{{"token", s->token},
                              {"person", person},
                              {"rate", options_.sample_rate},
                              {"max_message_bytes", options_.max_message_bytes}}
                   .dump()};
}

MicReply MicInputs::audio(const std::string& person, const std::string& token,
                          const std::string& bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  MicReply reply;
  Source* s = source_locked(person, &token, reply);
  if (!s) return reply;
  if (s->ended)
    return refuse(409, fmt::format("stream --mic: person {}'s input has ended", person));
  if (bytes.size() > options_.max_message_bytes) {
    ++s->refused;
    return refuse(413, fmt::format("stream --mic: a message of {} bytes (at most {})", bytes.size(),
                                   options_.max_message_bytes));
  }
  if (bytes.size() % 2) {
    ++s->refused;
    return refuse(
        400, fmt::format("stream --mic: {} bytes is not 16-bit PCM (an odd count)", bytes.size()));
  }
  const auto now = Clock::now();
  ++s->messages;
  s->last = now;
  s->sending = true;
  const int64_t n = static_cast<int64_t>(bytes.size() / 2);
  if (started_ && (!audio_ || !over_.empty()))  // another page ended it, or the stream did
    return refuse(409, fmt::format("stream --mic: the stream's input has ended ({})",
                                   over_.empty() ? "the stream stopped" : over_));
  if (!started_) {
    s->before_start += n;
    return {200, nlohmann::json{{"kept", 0}, {"waiting", true}}.dump()};
  }
  // Real time and the slack since the start, less what was admitted already.
  const double since = std::chrono::duration<double>(now - start_).count();
  const int64_t allowed =
      static_cast<int64_t>(std::floor((since + options_.slack_s) * options_.sample_rate)) -
      (s->kept + s->dropped_full);
  const int64_t take = std::clamp<int64_t>(allowed, 0, n);
  s->dropped_ahead += n - take;
  std::vector<float> samples(static_cast<size_t>(take));
  for (int64_t i = 0; i < take; ++i) {
    int16_t v;
    std::memcpy(&v, bytes.data() + 2 * i, 2);
    samples[i] = v / 32768.0f;
  }
  const int p = person_index(person);
  const int64_t pushed = static_cast<int64_t>(audio_->try_push(p, samples.data(), samples.size()));
  for (int64_t i = 0; i < pushed; ++i) s->sum_squares += double(samples[i]) * samples[i];
  if (s->spool && pushed > 0 &&
      std::fwrite(bytes.data(), 2, static_cast<size_t>(pushed), s->spool) !=
          static_cast<size_t>(pushed)) {
    std::fclose(s->spool);  // a full disk: the recording stops, the stream goes on
    std::remove(s->spool_path.c_str());
    s->spool = nullptr;
  }
  s->dropped_full += take - pushed;
  s->kept += pushed;
  return {200, nlohmann::json{{"kept", pushed}, {"dropped", n - pushed}}.dump()};
}

MicReply MicInputs::end(const std::string& person, const std::string& token) {
  std::lock_guard<std::mutex> lock(mu_);
  MicReply reply;
  Source* s = source_locked(person, &token, reply);
  if (!s) return reply;
  if (!started_) {  // the page may come back (or another take the person)
    s->claimed = false;
    s->token.clear();
    return {200, R"({"ended":false,"released":true})"};
  }
  if (!s->ended) {
    s->ended = true;
    const int p = person_index(person);
    if (audio_) audio_->end(p);
    if (over_.empty()) over_ = fmt::format("person {}'s page closed its microphone", person);
  }
  return {200, R"({"ended":true})"};
}

bool MicInputs::all_claimed() const {
  std::lock_guard<std::mutex> lock(mu_);
  for (int p : people_)
    if (!sources_[p].claimed) return false;
  return true;
}

bool MicInputs::all_sending() const {
  std::lock_guard<std::mutex> lock(mu_);
  for (int p : people_)
    if (!sources_[p].claimed || !sources_[p].sending) return false;
  return true;
}

void MicInputs::start(LiveAudio* audio, const std::string& record_dir) {
  std::lock_guard<std::mutex> lock(mu_);
  audio_ = audio;
  started_ = true;
  start_ = Clock::now();
  record_dir_ = record_dir;
  if (record_dir.empty()) return;
  std::filesystem::create_directories(record_dir);
  for (int p : people_) {
    Source& s = sources_[p];
    s.spool_path = record_dir + "/.mic_" + kNames[p] + ".pcm.part";
    s.spool = std::fopen(s.spool_path.c_str(), "wb");
    if (!s.spool) throw InputError(fmt::format("{}: cannot write", s.spool_path));
  }
}

std::vector<std::string> MicInputs::save_recordings() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::string> written;
  for (int p : people_) {
    Source& s = sources_[p];
    if (!s.spool) continue;
    std::fclose(s.spool);
    s.spool = nullptr;
    Audio a;
    a.sample_rate = options_.sample_rate;
    {
      std::FILE* f = std::fopen(s.spool_path.c_str(), "rb");
      if (!f) throw InputError(fmt::format("{}: cannot read back", s.spool_path));
      int16_t buf[4096];
      for (size_t n; (n = std::fread(buf, 2, 4096, f)) > 0;)
        for (size_t i = 0; i < n; ++i) a.samples.push_back(buf[i] / 32768.0f);
      std::fclose(f);
    }
    const std::string path = record_dir_ + "/mic_" + kNames[p] + ".wav";
    write_wav(path, a);
    std::remove(s.spool_path.c_str());
    written.push_back(path);
  }
  return written;
}

void MicInputs::detach() {
  std::lock_guard<std::mutex> lock(mu_);
  audio_ = nullptr;
}

std::string MicInputs::over() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!over_.empty() || !started_) return over_;
  const auto now = Clock::now();
  for (int p : people_) {
    const auto last = std::max(sources_[p].last, start_);
    if (std::chrono::duration<double>(now - last).count() > options_.idle_s)
      return fmt::format("person {}'s page sent no audio for {:.1f} s", kNames[p], options_.idle_s);
  }
  return "";
}

nlohmann::json MicInputs::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  nlohmann::json j = nlohmann::json::object();
  for (int p : people_) {
    const Source& s = sources_[p];
    const double rate = options_.sample_rate;
    j[kNames[p]] = {
        {"messages", s.messages},
        {"kept_s", s.kept / rate},
        {"level_dbfs", s.kept ? nlohmann::json(10 * std::log10(s.sum_squares / s.kept + 1e-9))
                              : nlohmann::json(nullptr)},
        {"before_start_s", s.before_start / rate},
        {"dropped_ahead_of_real_time_s", s.dropped_ahead / rate},
        {"dropped_buffer_full_s", s.dropped_full / rate},
        {"refused_requests", s.refused},
        {"ended_by_page", s.ended}};
  }
  return j;
}

}  // namespace sa::app
