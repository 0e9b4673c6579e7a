// The director while streaming (socialagent stream): it hears the conversation as it comes.
//   - LiveVoiceActivity: who speaks when, from the audio received so far (the offline voice
//     activity's rule, agent/README.md: 20-ms frames, 30 dB below the loud frames' level, gaps
//     under 0.3 s merged, segments under 0.2 s dropped; the level from what has been heard,
//     so the first seconds' segments may change as it settles). A transcript of "<speech>"
//     entries, as offline without words.
//   - LiveDirector: asks a Director each round with that transcript. The rules director answers
//     at once, inside the round; an LLM director is asked off the critical path: its request
//     runs on its own thread on a copy of the round's view (without the motion), and the
//     signals it returns apply from the first round after they arrive (the record says which
//     round asked and which applied); a signal that would have started in frames already sent
//     starts at the round's first new frame instead, its length kept (`signals_delayed_s`).
//     The rounds never wait for it.
#pragma once

#include <future>
#include <memory>
#include <mutex>
#include <vector>

#include "agent/director.h"

namespace sa::agent {

class LiveVoiceActivity {
 public:
  explicit LiveVoiceActivity(int sample_rate);
  // The next samples of person p (in order, from the first).
  void feed(int person, const std::vector<float>& samples);
  // Both people's speech segments so far.
  Transcript transcript() const;

 private:
  int rate_, hop_;
  std::vector<double> db_[2];      // per 20-ms frame
  std::vector<float> partial_[2];  // samples short of a whole frame
};

class LiveDirector {
 public:
  // `director` designs the scene now (from no words: the config's context) and directs the
  // rounds; `async`: ask it off the critical path (an LLM).
  LiveDirector(std::unique_ptr<Director> director, bool async);
  ~LiveDirector();  // waits for a request in flight

  const SceneDesign& scene() const { return scene_; }
  // The round's signals: the director's answer now (sync) or the answers that arrived since the
  // last round (async; a new request starts when none is in flight).
  std::vector<Signal> direct(const RoundView& view, const Transcript& transcript,
                             nlohmann::json& record);
  // The director's summary, once a request in flight has ended (its answer is then unused).
  nlohmann::json summary();
  int requests() const { return requests_; }
  int applied() const { return applied_; }

 private:
  struct Answer {
    std::vector<Signal> signals;
    nlohmann::json record;
    int asked_round = 0;
  };
  std::unique_ptr<Director> director_;
  bool async_;
  SceneDesign scene_;
  std::future<Answer> pending_;
  int requests_ = 0, applied_ = 0;
};

}  // namespace sa::agent
