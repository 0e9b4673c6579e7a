// Turn-taking features of one speech track (issue 46, "a generator that listens"): per motion
// frame whether the person speaks, how long their current stretch of speech has lasted and how
// long ago their last one ended. Appended to a track's audio features (audio.turn_features),
// they reach the model as the partner's too, so a listener can time a nod to the partner's
// pause (listeners backchannel a few hundred milliseconds into the speaker's pauses) from one
// frame's condition. Causal but for the gap filling (a pause shorter than kTurnGapS is speech).
#pragma once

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
std::vector<float> voice_activity(const Audio& audio, double fps);

// [frames, kTurnFeatureDim] from per-frame voice activity at fps: speaking (0/1), the current
// stretch's length so far / kTurnCapS (0 in silence), the time since the last stretch ended /
// kTurnCapS (0 while speaking, and 1 before any speech), each capped at 1; then, with `bank`,
// the bank of the time since the last end, through speech too (all 0 before the first end).
FeatureMatrix turn_features_from_activity(const std::vector<float>& active, double fps,
                                          bool bank = false);

// Both steps of `audio`.
FeatureMatrix turn_features(const Audio& audio, double fps, bool bank = false);

}  // namespace sa
