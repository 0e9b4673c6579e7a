// Live generation (socialagent stream): both people's audio arrives as it is spoken
// (data/audio/live_audio.h), and each round makes the next `hop` frames of both people as soon
// as the audio for them is there. The round's window of K frames ends at the newest frame (it
// starts at frame 0 until K frames exist); every frame made before is the window's inpainted
// prefix, so no frame already sent ever changes. Audio features are computed on the audio
// received so far, from a margin before the window (their rows equal those of the whole
// prefix), and the frames, round records and audio no later round reads are handed to the sink
// and let go of: a round's cost and the memory held do not grow with the conversation.
#pragma once

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "data/audio/audio_features.h"
#include "data/audio/live_audio.h"
#include "data/audio/turn_features.h"
#include "infer/dyad_generator.h"

namespace sa {

struct LiveOptions {
  double hop_s = StreamConfig{}.hop_s;  // new frames per round (stream.hop_s's default)
  bool realtime = true;                 // latency is measured (the audio arrives at its own pace)
  double margin_s =
      StreamConfig{}.margin_s;  // audio before the window the features are computed over
  double max_hop_s =
      StreamConfig{}.max_hop_s;  // the falling-back hop's limit when rounds fall behind
  // A round's DDIM steps (0: infer.ddim_steps); rounds that fall behind take fewer, down to
  // min_ddim_steps, before the hop grows; ten rounds in a row under half their hop step back.
  int ddim_steps = 0, min_ddim_steps = StreamConfig{}.min_ddim_steps;
  uint64_t seed = 0;
};

struct LiveSink {
  // Frames [first, first + count) of the conversation are new: in `dyad.motion[p]` at
  // first - dyad.first_frame. `arrived_s[k]` is when the audio for frame first + k had arrived
  // and `now_s` is now (seconds since the audio began). They are dropped after this call.
  std::function<void(int64_t first, int64_t count, const GeneratedDyad& dyad,
                     const std::vector<double>& arrived_s, double now_s)>
      frames;
  // The round's record (as `generate` writes them in rounds.jsonl); kept in the result's
  // dyad.rounds when not given.
  std::function<void(nlohmann::json round)> round;
};

struct LiveResult {
  GeneratedDyad dyad;  // the signals; the last window's frames; rounds without a round sink
  int64_t frames = 0;  // sent
  std::vector<double> latency_s;  // per frame: written minus its audio's arrival
  double compute_s = 0;           // the rounds' own time
  int rounds = 0, late_rounds = 0;
  double final_hop_s = 0;
  int final_ddim_steps = 0;
  bool stopped = false;  // by `stop` before the audio ended
};

// The q-quantile (0..1, linearly interpolated) of the frames' latency; 0 without frames.
double latency_quantile(const LiveResult& result, double q);

// Streams `audio` (its producers started by the caller) through `generator` until both tracks
// end or `stop`, polled while waiting, says so (Ctrl-C). `director`, when given, is asked at
// the start of every round, as in `generate`.
LiveResult run_live(DyadGenerator& generator, LiveAudio& audio, const AudioFeatureOptions& features,
                    const SignalSet& signals, const LiveOptions& options, const LiveSink& sink,
                    const RoundDirector& director = {}, const std::function<bool()>& stop = {});

// The audio features of frames [first, frames) of person p's track, computed over the audio
// received from frame `from_frame` on (moved back by up to a second to a frame whose sample
// offset is a whole number of mel hops, so the rows match the prefix's; that frame is `first`);
// the turn-taking columns (AudioFeatureOptions::turn) from all the audio still kept, speech
// judged against `loud_db` (the track's loud level so far, data/audio/turn_features.h LoudLevel;
// NaN: the kept audio's own, which through a long pause is the room's noise).
struct LiveFeatures {
  FeatureMatrix rows;
  int64_t first = 0;
};
LiveFeatures live_features(const LiveAudio& audio, int person, int64_t from_frame, int64_t frames,
                           const AudioFeatureOptions& o,
                           double loud_db = std::numeric_limits<double>::quiet_NaN());

// The turn-taking columns' speech threshold while streaming: both tracks' loud levels over all
// that has arrived (LoudLevel), heard each round before the audio is let go of.
class LiveLevels {
 public:
  LiveLevels(int sample_rate, double fps);
  void hear(const LiveAudio& audio);  // what has arrived since the last time
  double db(int person) const { return level_[person].db(); }

 private:
  LoudLevel level_[2];
  int64_t heard_ = 0;
};

// A round's features, both people's, as run_live computes them: frames [.., frames) from
// `from_frame` (the window's start less the margin; person b's from person a's first frame);
// with the turn-taking columns, `levels` first hears what has arrived.
struct RoundFeatures {
  LiveFeatures a, b;
};
RoundFeatures round_features(const LiveAudio& audio, LiveLevels& levels, int64_t from_frame,
                             int64_t frames, const AudioFeatureOptions& o);

}  // namespace sa
