// Turn-taking features of one speech track (issue 46, "a generator that listens"): per motion
// frame whether the person speaks, how long their current stretch of speech has lasted and how
// long ago their last one ended. Appended to a track's audio features (audio.turn_features),
// they reach the model as the partner's too, so a listener can time a nod to the partner's
// pause (listeners backchannel a few hundred milliseconds into the speaker's pauses) from one
// frame's condition. Causal but for the gap filling (a pause shorter than kTurnGapS is speech).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "data/audio/audio_io.h"
#include "data/feature_matrix.h"

namespace sa {

// The time since the last stretch ended as a bank of Gaussian bumps (centred every
// kTurnBankStepS from kTurnBankStepS / 2, width kTurnBankWidthS), running on through the speech
// that follows until the next end: a response timed to the pause (a nod 0.3 s into it, lasting
// a second, while the speaker has already resumed) is then a linear read-out of each of its
// frames' condition. (Zero while speaking, the bank left the nod's last second unread: the
// speaker resumes 0.35-0.55 s into a pause.)
constexpr int kTurnBank = 10;
constexpr double kTurnBankStepS = 0.2;
constexpr double kTurnBankWidthS = 0.12;
constexpr int kTurnFeatureDim = 3;  // without the bank

// The number of columns: kTurnFeatureDim, and kTurnBank more with the bank.
inline int turn_feature_dim(bool bank) { return kTurnFeatureDim + (bank ? kTurnBank : 0); }
constexpr double kTurnGapS = 0.15;      // silences shorter than this inside speech are speech
constexpr double kTurnCapS = 3.0;       // the two durations saturate here (features in [0, 1])
constexpr double kTurnBelowDb = 30;     // speech: within this of the track's loud level
constexpr double kTurnFloorDbfs = -55;  // ... and above this absolute level

// Per motion frame of `audio` (round(duration * fps) frames): 1 where the track speaks, else 0.
// Speech is a frame within kTurnBelowDb of the loud level (and above kTurnFloorDbfs): the 98th
// percentile of the frames' levels (dBFS), the track's own unless `loud_db` (not NaN) gives it
// (a live stream's: LoudLevel over all it has heard).
std::vector<float> voice_activity(const Audio& audio, double fps,
                                  double loud_db = std::numeric_limits<double>::quiet_NaN());

// [frames, kTurnFeatureDim] from per-frame voice activity at fps: speaking (0/1), the current
// stretch's length so far / kTurnCapS (0 in silence), the time since the last stretch ended /
// kTurnCapS (0 while speaking, and 1 before any speech), each capped at 1; then, with `bank`,
// the bank of the time since the last end, through speech too (all 0 before the first end).
FeatureMatrix turn_features_from_activity(const std::vector<float>& active, double fps,
                                          bool bank = false);

// Both steps of `audio`.
FeatureMatrix turn_features(const Audio& audio, double fps, bool bank = false,
                            double loud_db = std::numeric_limits<double>::quiet_NaN());

// The loud level of a track heard piece by piece (a live stream): the 98th percentile of the
// levels of its motion frames (frame f: samples [f, f + 1) * rate / fps from the first fed) so
// far, to 0.1 dB. A stream's track is let go of as it goes, so the level of the audio still
// kept is not the track's: through a long pause it is the room's noise, which then reads as
// speech.
class LoudLevel {
 public:
  LoudLevel(int sample_rate, double fps);
  // The track's next samples, in order from its first.
  void feed(const float* samples, size_t n);
  // NaN before a whole frame was fed.
  double db() const;

 private:
  static constexpr double kLowDb = -140, kBinDb = 0.1;
  double per_frame_;
  int64_t fed_ = 0, frame_ = 0;  // samples fed; the frame being summed
  double sum_ = 0;               // its squares so far
  int64_t count_ = 0;            // whole frames
  std::vector<int64_t> bins_;
};

}  // namespace sa
