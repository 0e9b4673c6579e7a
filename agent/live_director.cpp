#include "agent/live_director.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "agent/transcript.h"

namespace sa::agent {

LiveVoiceActivity::LiveVoiceActivity(int sample_rate)
    : rate_(sample_rate), hop_(std::max(1, sample_rate / 50)) {}

void LiveVoiceActivity::feed(int person, const std::vector<float>& samples) {
  std::vector<float>& part = partial_[person];
  part.insert(part.end(), samples.begin(), samples.end());
  size_t i = 0;
  for (; i + hop_ <= part.size(); i += hop_) {
    double e = 0;
    for (int k = 0; k < hop_; ++k) e += part[i + k] * part[i + k];
    db_[person].push_back(10 * std::log10(e / hop_ + 1e-12));
  }
  part.erase(part.begin(), part.begin() + static_cast<ptrdiff_t>(i));
}

Transcript LiveVoiceActivity::transcript() const {
  Transcript t;
  t.from_voice_activity = true;
  const double dt = double(hop_) / rate_;
  for (int p = 0; p < 2; ++p)
    for (const auto& [s, e] : speech_segments_from_levels(db_[p], dt))
      t.words.push_back({p, "<speech>", s, e});
  std::stable_sort(t.words.begin(), t.words.end(),
                   [](const Word& a, const Word& b) { return a.start < b.start; });
  return t;
}

LiveDirector::LiveDirector(std::unique_ptr<Director> director, bool async)
    : director_(std::move(director)), async_(async) {
  Transcript none;
  none.from_voice_activity = true;
  scene_ = director_->design_scene(none);
}

LiveDirector::~LiveDirector() {
  if (pending_.valid()) pending_.wait();
}

nlohmann::json LiveDirector::summary() {
  if (pending_.valid()) pending_.wait();
  return director_->summary();
}

std::vector<Signal> LiveDirector::direct(const RoundView& view, const Transcript& transcript,
                                         nlohmann::json& record) {
  if (!async_) {
    ++requests_;
    ++applied_;
    return director_->direct_round(scene_, view, transcript, record);
  }
  std::vector<Signal> out;
  if (pending_.valid() && pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    Answer a = pending_.get();
    out = std::move(a.signals);
    // Meant from the asking round's frames, which are sent by now: each signal starts at the
    // first frame still to come and keeps its length (a late look, not none).
    double moved = 0;
    for (Signal& s : out) {
      if (s.start_s >= view.start_s) continue;
      moved = std::max(moved, view.start_s - s.start_s);
      s.start_s = view.start_s;
    }
    record = std::move(a.record);
    record["asked_in_round"] = a.asked_round;
    record["applied_in_round"] = view.round;
    record["signals_delayed_s"] = moved;
    ++applied_;
  }
  if (!pending_.valid()) {
    RoundView copy = view;  // the motion is the stream's, changing: the request goes without it
    copy.motion[0] = copy.motion[1] = nullptr;
    ++requests_;
    pending_ = std::async(std::launch::async, [this, copy, transcript] {
      Answer a;
      a.asked_round = copy.round;
      a.signals = director_->direct_round(scene_, copy, transcript, a.record);
      return a;
    });
  }
  return out;
}

}  // namespace sa::agent
