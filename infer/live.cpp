#include "infer/live.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/log.h"
#include "data/audio/mel_features.h"

namespace sa {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

FeatureMatrix live_features(const Audio& audio, int64_t from_frame, int64_t frames,
                            const AudioFeatureOptions& o) {
  const MelOptions mel;
  const double per_frame = audio.sample_rate / o.fps;  // samples a frame
  // Back, by up to a second, to a frame that starts on a whole mel hop, so the segment's rows
  // are the prefix's (every third frame at 30 fps and 16 kHz). A rate where none does keeps
  // `from_frame`: its rows then differ from the prefix's by the interpolation, not by the cost.
  auto on_hop = [&](int64_t f) {
    const double at = f * per_frame;
    const int64_t sample = std::llround(at);
    return std::abs(at - sample) < 1e-6 && sample % mel.hop_length == 0;
  };
  const int64_t wanted = std::max<int64_t>(0, from_frame);
  int64_t s0 = wanted;
  while (s0 > 0 && wanted - s0 < std::llround(o.fps) && !on_hop(s0)) --s0;
  if (!on_hop(s0)) s0 = wanted;
  const auto begin = static_cast<size_t>(std::llround(s0 * per_frame));
  const auto end =
      std::min(audio.samples.size(), static_cast<size_t>(std::llround(frames * per_frame)));
  Audio segment;
  segment.sample_rate = audio.sample_rate;
  if (end > begin)
    segment.samples.assign(audio.samples.begin() + begin, audio.samples.begin() + end);
  const FeatureMatrix f = audio_features(segment, o);
  FeatureMatrix out = FeatureMatrix::Zero(frames, audio_feature_dim(o));
  for (int64_t r = 0; r < f.rows() && s0 + r < frames; ++r) out.row(s0 + r) = f.row(r);
  return out;
}

LiveResult run_live(DyadGenerator& generator, const Audio& a_in, const Audio& b_in,
                    const AudioFeatureOptions& features, const SignalSet& signals,
                    const LiveOptions& options, const LiveSink& sink,
                    const std::function<bool()>& stop) {
  const Audio a = resample_audio(a_in, features.sample_rate);
  const Audio b = resample_audio(b_in, features.sample_rate);
  const double fps = generator.meta().store.fps;
  const int K = generator.meta().store.clip_frames;
  const int64_t total = aligned_frames(std::max(a.duration(), b.duration()), fps);
  const int margin = static_cast<int>(std::lround(options.margin_s * fps));
  int hop = std::max(1, static_cast<int>(std::lround(options.hop_s * fps)));
  const int max_hop = std::max(hop, static_cast<int>(std::lround(options.max_hop_s * fps)));
  // The silence that pads the window past the newest audio: the features of a second of zeros.
  Audio quiet;
  quiet.sample_rate = features.sample_rate;
  quiet.samples.assign(features.sample_rate, 0.0f);
  DyadRun run = generator.begin(signals, options.seed, audio_features(quiet, features));

  LiveResult result;
  const Clock::time_point t0 = Clock::now();
  int64_t sent = 0;
  while (sent < total) {
    if (stop && stop()) {
      result.stopped = true;
      break;
    }
    const int64_t need = std::min<int64_t>(total, sent + hop);
    // The audio for frame f has arrived at (f + 1) / fps.
    if (options.realtime)
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(need / fps)));
    const Clock::time_point round_start = Clock::now();
    const int start = static_cast<int>(std::max<int64_t>(0, need - K));
    const FeatureMatrix fa = live_features(a, start - margin, need, features);
    const FeatureMatrix fb = live_features(b, start - margin, need, features);
    const RoundSpan span{start, static_cast<int>(sent - start), need};
    generator.run_round(run, span, fa, fb);
    result.compute_s += seconds_since(round_start);
    ++result.rounds;
    std::vector<double> arrived(need - sent);
    for (int64_t f = sent; f < need; ++f)
      arrived[f - sent] = options.realtime ? (f + 1) / fps : 0.0;
    if (sink) sink(sent, need - sent, run.out, arrived, options.realtime ? seconds_since(t0) : 0);
    const double written = seconds_since(t0);
    for (double t : arrived) result.latency_s.push_back(written - t);
    sent = need;
    // Behind: the next round's audio is already there. Longer rounds cost less per frame.
    if (options.realtime && sent < total && written > (sent + hop) / fps) {
      ++result.late_rounds;
      if (hop < max_hop) {
        const int longer = std::min(max_hop, hop + std::max(1, hop / 2));
        log::warn(
            "stream: round {} ended {:.2f} s after its audio, behind the next one's; hop "
            "{:.2f} -> {:.2f} s",
            result.rounds, written - sent / fps, hop / fps, longer / fps);
        hop = longer;
      } else {
        log::warn("stream: round {} ended {:.2f} s after its audio at the longest hop ({:.2f} s)",
                  result.rounds, written - sent / fps, hop / fps);
      }
    }
  }
  result.final_hop_s = hop / fps;
  run.out.signals = run.signals;
  result.dyad = std::move(run.out);
  return result;
}

}  // namespace sa
