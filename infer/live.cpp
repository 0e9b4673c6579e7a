#include "infer/live.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/log.h"
#include "data/audio/mel_features.h"
#include "data/audio/turn_features.h"
#include "infer/pacer.h"

namespace sa {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

LiveFeatures live_features(const LiveAudio& audio, int person, int64_t from_frame, int64_t frames,
                           const AudioFeatureOptions& o, double loud_db) {
  const MelOptions mel;
  const double per_frame = audio.sample_rate() / o.fps;  // samples a frame
  // Back, by up to a second, to a frame that starts on a whole mel hop, so the segment's rows
  // are the prefix's (every third frame at 30 fps and 16 kHz). A rate where none does keeps
  // `from_frame`: its rows then differ from the prefix's by the interpolation, not by the cost.
  auto on_hop = [&](int64_t f) {
    const double at = f * per_frame;
    const int64_t sample = std::llround(at);
    return std::abs(at - sample) < 1e-6 && sample % mel.hop_length == 0;
  };
  const int64_t wanted = std::clamp<int64_t>(from_frame, 0, frames);
  int64_t s0 = wanted;
  while (s0 > 0 && wanted - s0 < std::llround(o.fps) && !on_hop(s0)) --s0;
  if (!on_hop(s0)) s0 = wanted;
  const int64_t end = std::min<int64_t>(audio.held(), std::llround(frames * per_frame));
  AudioFeatureOptions base = o;
  base.turn = false;
  const FeatureMatrix f = audio_features(
      audio.segment(person, static_cast<int64_t>(std::llround(s0 * per_frame)), end), base);
  LiveFeatures out;
  out.first = s0;
  out.rows = FeatureMatrix::Zero(frames - s0, audio_feature_dim(o));
  const int64_t n = std::min<int64_t>(f.rows(), frames - s0);
  out.rows.topLeftCorner(n, f.cols()) = f.topRows(n);
  if (o.turn) {
    // The turn-taking columns from all the audio still kept (from the first whole frame after
    // what run_live released: at least the window, its margin and two seconds): a pause reaches
    // back past the segment, up to there. (They once read the track from its first sample,
    // which run_live releases: the stream stopped after ten seconds on "sample 0 was released".)
    const int64_t t0 =
        std::min<int64_t>(s0, static_cast<int64_t>(std::ceil(audio.released() / per_frame - 1e-9)));
    const FeatureMatrix turn = turn_features(
        audio.segment(person, static_cast<int64_t>(std::llround(t0 * per_frame)), end), o.fps,
        o.turn_bank, loud_db);
    const int64_t m = std::clamp<int64_t>(turn.rows() - (s0 - t0), 0, frames - s0);
    out.rows.block(0, f.cols(), m, turn.cols()) = turn.middleRows(s0 - t0, m);
  }
  return out;
}

double latency_quantile(const LiveResult& result, double q) {
  std::vector<double> v = result.latency_s;
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - i) * (v[i + 1] - v[i]) : v[i];
}

namespace {

// The pacer's change, said as the stream's log says it.
void log_pace(const PaceChange& c, int round, double behind_s, double fps) {
  using Kind = PaceChange::Kind;
  const std::string late =
      fmt::format("stream: round {} ended {:.2f} s after its audio", round, behind_s);
  const std::string easy = "stream: caught up (10 rounds under half their hop)";
  switch (c.kind) {
    case Kind::kNone:
      break;
    case Kind::kFewerSteps:
      log::warn("{}, behind the next one's; DDIM steps {} -> {}", late, c.from, c.to);
      break;
    case Kind::kLongerHop:
      log::warn("{}, behind the next one's; hop {:.2f} -> {:.2f} s", late, c.from / fps,
                c.to / fps);
      break;
    case Kind::kAtLongestHop:
      log::warn("{} at the longest hop ({:.2f} s)", late, c.from / fps);
      break;
    case Kind::kShorterHop:
      log::info("{}; hop {:.2f} -> {:.2f} s", easy, c.from / fps, c.to / fps);
      break;
    case Kind::kMoreSteps:
      log::info("{}; DDIM steps {} -> {}", easy, c.from, c.to);
      break;
  }
}

// Frames [sent, need) and the rounds' records to the sink, each frame's latency measured.
void hand_over(LiveResult& result, DyadRun& run, const LiveSink& sink, const LiveAudio& audio,
               const std::vector<double>& arrived, int64_t sent, int64_t need, bool realtime) {
  const double written = audio.clock_s();
  if (sink.frames) sink.frames(sent, need - sent, run.out, arrived, realtime ? written : 0);
  if (realtime)
    for (double t : arrived) result.latency_s.push_back(written - t);
  if (sink.round) {
    for (auto& r : run.out.rounds) sink.round(std::move(r));
    run.out.rounds = nlohmann::json::array();
  }
}

}  // namespace

LiveLevels::LiveLevels(int sample_rate, double fps)
    : level_{LoudLevel(sample_rate, fps), LoudLevel(sample_rate, fps)} {}

void LiveLevels::hear(const LiveAudio& audio) {
  const int64_t held = audio.held();
  for (int p = 0; p < 2; ++p) {
    const Audio a = audio.segment(p, heard_, held);
    level_[p].feed(a.samples.data(), a.samples.size());
  }
  heard_ = held;
}

RoundFeatures round_features(const LiveAudio& audio, LiveLevels& levels, int64_t from_frame,
                             int64_t frames, const AudioFeatureOptions& o) {
  if (o.turn) levels.hear(audio);
  RoundFeatures r;
  r.a = live_features(audio, 0, from_frame, frames, o, levels.db(0));
  r.b = live_features(audio, 1, r.a.first, frames, o, levels.db(1));
  return r;
}

LiveResult run_live(DyadGenerator& generator, LiveAudio& audio, const AudioFeatureOptions& features,
                    const SignalSet& signals, const LiveOptions& options, const LiveSink& sink,
                    const RoundDirector& director, const std::function<bool()>& stop) {
  const double fps = generator.meta().store.fps;
  const double per_frame = audio.sample_rate() / fps;
  const int K = generator.meta().store.clip_frames;
  const int margin = static_cast<int>(std::lround(options.margin_s * fps));
  // The audio for frame f has arrived with sample end_sample(f) - 1.
  auto end_sample = [&](int64_t f) { return static_cast<int64_t>(std::ceil((f + 1) * per_frame)); };
  // The silence that pads the window past the newest audio: the features of a second of zeros.
  Audio quiet;
  quiet.sample_rate = features.sample_rate;
  quiet.samples.assign(features.sample_rate, 0.0f);
  DyadRun run = generator.begin(signals, options.seed, audio_features(quiet, features));
  PacerOptions po;
  po.hop = std::max(1, static_cast<int>(std::lround(options.hop_s * fps)));
  po.max_hop = static_cast<int>(std::lround(options.max_hop_s * fps));
  po.ddim_steps = options.ddim_steps > 0 ? options.ddim_steps : generator.infer().ddim.steps;
  po.min_steps = options.min_ddim_steps;
  Pacer pacer(po);

  LiveLevels levels(audio.sample_rate(), fps);
  LiveResult result;
  int64_t sent = 0;
  for (;;) {
    if (stop && stop()) {
      result.stopped = true;
      break;
    }
    int64_t need = sent + pacer.hop();
    const int64_t held = audio.wait_for(end_sample(need - 1), stop);
    if (held < end_sample(need - 1)) {
      if (!audio.ended()) {  // stopped while waiting
        result.stopped = true;
        break;
      }
      need = std::min<int64_t>(need, aligned_frames(double(held) / audio.sample_rate(), fps));
      if (need <= sent) break;
    }
    const Clock::time_point round_start = Clock::now();
    const int start = static_cast<int>(std::max<int64_t>(0, need - K));
    const RoundFeatures f = round_features(audio, levels, start - margin, need, features);
    run.ddim_steps = pacer.ddim_steps();
    generator.run_round(run, RoundSpan{start, static_cast<int>(sent - start), need, f.a.first},
                        f.a.rows, f.b.rows, director);
    run.out.rounds.back()["ddim_steps"] = run.ddim_steps;
    run.out.rounds.back()["hop_s"] = pacer.hop() / fps;
    const double round_s = std::chrono::duration<double>(Clock::now() - round_start).count();
    result.compute_s += round_s;
    ++result.rounds;
    std::vector<double> arrived(need - sent, 0.0);
    for (int64_t f = sent; f < need && options.realtime; ++f)
      arrived[f - sent] = audio.arrived_s(end_sample(f) - 1);
    hand_over(result, run, sink, audio, arrived, sent, need, options.realtime);
    sent = need;
    // What no later round reads: frames before its window, audio before its features' margin.
    drop_sent_frames(run.out, sent - K);
    audio.release_before(
        std::max<int64_t>(0, static_cast<int64_t>((sent - K - margin - 2 * fps) * per_frame)));
    if (!options.realtime) continue;
    // Behind: the next round's audio is already there.
    const bool behind = !audio.ended() && audio.held() >= end_sample(sent + pacer.hop() - 1);
    const PaceChange change = pacer.after_round(behind, round_s, fps);
    result.late_rounds += change.behind();
    log_pace(change, result.rounds, audio.clock_s() - arrived.back(), fps);
  }
  result.frames = sent;
  result.final_hop_s = pacer.hop() / fps;
  result.final_ddim_steps = pacer.ddim_steps();
  run.out.signals = run.signals;
  result.dyad = std::move(run.out);
  return result;
}

}  // namespace sa
