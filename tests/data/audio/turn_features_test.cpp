// The turn-taking features: voice activity of a track with known speech (tone bursts in
// silence), a word gap filled, the stretch's length and the time since its end at known frames.
#include "data/audio/turn_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data/audio/audio_features.h"

namespace sa {
namespace {

// Silence, then a 0.3 amplitude tone on [from, to) seconds for each span.
Audio bursts(double seconds, const std::vector<std::pair<double, double>>& spans) {
  Audio a;
  a.sample_rate = 16000;
  a.samples.assign(static_cast<size_t>(seconds * a.sample_rate), 0.0f);
  for (auto [from, to] : spans)
    for (size_t i = static_cast<size_t>(from * 16000); i < static_cast<size_t>(to * 16000); ++i)
      a.samples[i] = 0.3f * static_cast<float>(std::sin(2 * M_PI * 220 * i / 16000.0));
  return a;
}

TEST(TurnFeatures, VoiceActivityFindsSpeechAndFillsWordGaps) {
  // Speech on 1.0-2.0 s and 2.1-2.5 s (a 0.1 s gap: one stretch), then 1.5 s of silence.
  const Audio a = bursts(4.0, {{1.0, 2.0}, {2.1, 2.5}});
  const std::vector<float> v = voice_activity(a, 30);
  ASSERT_EQ(v.size(), 120u);
  EXPECT_EQ(v[15], 0.0f);  // 0.5 s
  EXPECT_EQ(v[45], 1.0f);  // 1.5 s
  EXPECT_EQ(v[61], 1.0f);  // 2.03 s: inside the filled gap
  EXPECT_EQ(v[80], 0.0f);  // 2.67 s
  int on = 0;
  for (float x : v) on += x > 0.5f;
  EXPECT_NEAR(on, 45, 1);  // 1.0-2.5 s
}

TEST(TurnFeatures, DurationsSinceOnsetAndOffset) {
  std::vector<float> active(90, 0.0f);
  for (int f = 30; f < 60; ++f) active[f] = 1.0f;  // speech on 1-2 s at 30 fps
  const FeatureMatrix t = turn_features_from_activity(active, 30, true);
  ASSERT_EQ(t.rows(), 90);
  ASSERT_EQ(t.cols(), kTurnFeatureDim + kTurnBank);
  // Without the bank: the first three columns alone, the same values.
  const FeatureMatrix three = turn_features_from_activity(active, 30);
  ASSERT_EQ(three.cols(), kTurnFeatureDim);
  EXPECT_TRUE(three.isApprox(t.leftCols(kTurnFeatureDim)));
  EXPECT_EQ(t(10, 0), 0.0f);
  EXPECT_EQ(t(10, 2), 1.0f);  // before any speech: long since
  EXPECT_EQ(t(59, 0), 1.0f);
  EXPECT_NEAR(t(59, 1), 1.0 / kTurnCapS, 1e-5);  // a second into the stretch
  EXPECT_EQ(t(59, 2), 0.0f);
  EXPECT_EQ(t(66, 1), 0.0f);
  EXPECT_NEAR(t(66, 2), 7.0 / 30 / kTurnCapS, 1e-5);  // 0.23 s into the pause
  // The bank: 0.23 s into the pause is nearest the second bump (0.3 s), then the first (0.1 s).
  EXPECT_NEAR(t(66, 4), std::exp(-0.5 * std::pow((7.0 / 30 - 0.3) / kTurnBankWidthS, 2)), 1e-5);
  EXPECT_GT(t(66, 4), t(66, 3));
  EXPECT_GT(t(66, 3), t(66, 5));
  for (int b = 0; b < kTurnBank; ++b) EXPECT_EQ(t(59, 3 + b), 0.0f) << b;  // before any end
  for (int b = 0; b < kTurnBank; ++b) EXPECT_EQ(t(10, 3 + b), 0.0f) << b;  // before any speech
}

TEST(TurnFeatures, TheBankRunsOnThroughTheSpeechAfterAPause) {
  std::vector<float> active(120, 0.0f);
  for (int f = 0; f < 30; ++f) active[f] = 1.0f;    // speech 0-1 s,
  for (int f = 42; f < 120; ++f) active[f] = 1.0f;  // a pause of 0.4 s, speech again
  const FeatureMatrix t = turn_features_from_activity(active, 30, true);
  // 1.5 s (frame 45): speaking again, 0.5 s after the end at frame 30 (a frame counted at the
  // end: 16 frames), nearest the third bump (0.5 s).
  EXPECT_EQ(t(45, 0), 1.0f);
  EXPECT_EQ(t(45, 2), 0.0f);  // the pause column restarts with the speech
  const double since = 16.0 / 30;
  for (int b = 0; b < kTurnBank; ++b)
    EXPECT_NEAR(
        t(45, 3 + b),
        std::exp(-0.5 * std::pow((since - (b + 0.5) * kTurnBankStepS) / kTurnBankWidthS, 2)), 1e-5)
        << b;
  EXPECT_GT(t(45, 5), 0.9f);
}

TEST(TurnFeatures, AppendedToTheAudioFeaturesWhenAsked) {
  const Audio a = bursts(2.0, {{0.5, 1.5}});
  AudioFeatureOptions o;
  const FeatureMatrix plain = audio_features(a, o);
  o.turn = true;
  const FeatureMatrix with = audio_features(a, o);
  ASSERT_EQ(with.cols(), plain.cols() + kTurnFeatureDim);
  EXPECT_EQ(with.cols(), audio_feature_dim(o));
  EXPECT_EQ(with.rows(), plain.rows());
  EXPECT_TRUE(with.leftCols(plain.cols()).isApprox(plain));
  EXPECT_EQ(with(30, plain.cols()), 1.0f);  // 1.0 s: speaking
  EXPECT_EQ(with(5, plain.cols()), 0.0f);
  EXPECT_EQ(audio_feature_settings(o), "mel+turn");  // a store of the plain features is refused
  o.turn_bank = true;
  EXPECT_EQ(audio_features(a, o).cols(), plain.cols() + kTurnFeatureDim + kTurnBank);
  EXPECT_EQ(audio_feature_dim(o), plain.cols() + kTurnFeatureDim + kTurnBank);
  EXPECT_EQ(audio_feature_settings(o), "mel+turn+end-bank");
}

// The loud level of a track fed piece by piece is the one voice_activity takes of it whole: a
// tone of known level (0.3 amplitude: RMS 0.3/sqrt 2, -13.46 dBFS) and fed in uneven pieces.
TEST(TurnFeatures, TheLoudLevelFedPieceByPieceIsTheWholeTracks) {
  Audio a = bursts(6.0, {{0.5, 2.0}, {3.0, 5.5}});
  for (size_t i = 0; i < a.samples.size(); i += 7) a.samples[i] += 1e-4f;  // no exact silence
  LoudLevel level(16000, 30);
  EXPECT_TRUE(std::isnan(level.db()));
  level.feed(a.samples.data(), 100);  // under a frame (533.3 samples)
  EXPECT_TRUE(std::isnan(level.db()));
  for (size_t at = 100, n = 1; at < a.samples.size(); at += n, n = n * 3 % 4001 + 17)
    level.feed(a.samples.data() + at, std::min(n, a.samples.size() - at));
  EXPECT_NEAR(level.db(), 20 * std::log10(0.3 / std::sqrt(2.0)), 0.1);
  // Given as the loud level, it marks the same frames as the track's own.
  EXPECT_EQ(voice_activity(a, 30, level.db()), voice_activity(a, 30));
  // A louder level heard before (a stream's earlier speech) raises the threshold: the tone at
  // 35 dB under it is no longer speech.
  const std::vector<float> quiet = voice_activity(a, 30, level.db() + 35);
  for (float v : quiet) EXPECT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace sa
