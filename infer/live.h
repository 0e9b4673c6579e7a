// Live generation (socialagent stream): both people's audio arrives as it is spoken, and each
// round makes the next `hop` frames of both people as soon as the audio for them is there. The
// round's window of K frames ends at the newest frame (it starts at frame 0 until K frames
// exist); every frame made before is the window's inpainted prefix, so no frame already sent
// ever changes. Audio features are computed on the audio received so far, from a margin before
// the window (infer/live.cpp: mel rows equal those of the whole prefix), so a round's cost does
// not grow with the conversation.
#pragma once

#include <functional>
#include <vector>

#include "data/audio/audio_features.h"
#include "infer/dyad_generator.h"

namespace sa {

struct LiveOptions {
  double hop_s = 1.0;      // new frames per round (stream.hop_s)
  bool realtime = true;    // the audio arrives at its own pace (else: all of it at once)
  double margin_s = 1.0;   // audio before the window the features are computed over
  double max_hop_s = 2.0;  // the falling-back hop's limit when rounds fall behind
  uint64_t seed = 0;
};

// Frames [first, first + count) of `dyad` are new; `arrived_s[k]` is when the audio for frame
// first + k had arrived and `now_s` is now (seconds since the stream began; 0 without realtime).
using LiveSink = std::function<void(int64_t first, int64_t count, const GeneratedDyad& dyad,
                                    const std::vector<double>& arrived_s, double now_s)>;

struct LiveResult {
  GeneratedDyad dyad;
  std::vector<double> latency_s;  // per frame: written minus its audio's arrival
  double compute_s = 0;           // the rounds' own time
  int rounds = 0, late_rounds = 0;
  double final_hop_s = 0;
  bool stopped = false;  // by `stop` before the audio ended
};

// Streams audio tracks `a` and `b` (the whole recordings, released at their own pace with
// `realtime`) through `generator`; `stop`, polled between rounds, ends it early (Ctrl-C).
LiveResult run_live(DyadGenerator& generator, const Audio& a, const Audio& b,
                    const AudioFeatureOptions& features, const SignalSet& signals,
                    const LiveOptions& options, const LiveSink& sink,
                    const std::function<bool()>& stop = {});

// The audio features of frames [0, frames) from `audio` received up to that frame, computed
// over the samples from `from_frame` (moved back to a frame whose sample offset is a whole
// number of mel hops, so the rows match the prefix's); rows before it are zero.
FeatureMatrix live_features(const Audio& audio, int64_t from_frame, int64_t frames,
                            const AudioFeatureOptions& o);

}  // namespace sa
