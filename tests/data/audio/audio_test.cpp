#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "data/audio/audio_features.h"
#include "data/audio/audio_io.h"
#include "data/audio/mel_features.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

Audio tone(double hz, double seconds, int rate, float amp = 0.5f) {
  Audio a;
  a.sample_rate = rate;
  a.samples.resize(static_cast<size_t>(std::llround(seconds * rate)));
  for (size_t i = 0; i < a.samples.size(); ++i)
    a.samples[i] = amp * std::sin(2 * M_PI * hz * i / rate);
  return a;
}

TEST(AudioIo, StereoChannelSelectionAndMixdown) {
  test::TempDir dir;
  Audio left = tone(440, 0.5, 48000), right = tone(880, 0.5, 48000, 0.25f);
  write_wav_channels(dir / "st.wav", {left.samples, right.samples}, 48000);
  Audio c0 = read_audio(dir / "st.wav", 0), c1 = read_audio(dir / "st.wav", 1);
  EXPECT_EQ(c0.sample_rate, 48000);
  EXPECT_EQ(c0.samples.size(), left.samples.size());
  EXPECT_NEAR(c0.samples[100], left.samples[100], 1e-4);
  EXPECT_NEAR(c1.samples[100], right.samples[100], 1e-4);
  Audio mix = read_audio(dir / "st.wav");
  EXPECT_NEAR(mix.samples[100], 0.5f * (left.samples[100] + right.samples[100]), 1e-4);
  try {
    read_audio(dir / "st.wav", 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 channel(s)"), std::string::npos);
  }
}

TEST(AudioIo, CorruptEmptyAndMissingFilesAreInputErrors) {
  test::TempDir dir;
  test::write_text(dir / "junk.wav", "RIFF....WAVEjunkjunkjunk");
  test::write_text(dir / "empty.wav", "");
  for (const char* f : {"junk.wav", "empty.wav", "missing.wav"}) {
    try {
      read_audio(dir / f);
      FAIL() << f;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

TEST(AudioIo, ResampleKeepsDurationAndFrequency) {
  Audio a = resample_audio(tone(1000, 1.0, 44100), 16000);
  EXPECT_EQ(a.sample_rate, 16000);
  EXPECT_EQ(a.samples.size(), 16000u);
  // Zero crossings of a 1 kHz tone over the middle half second: about 1000.
  int crossings = 0;
  for (size_t i = 4001; i < 12000; ++i) crossings += (a.samples[i - 1] < 0) != (a.samples[i] < 0);
  EXPECT_NEAR(crossings, 1000, 4);
}

TEST(MelFeatures, PureTonePeaksInItsBand) {
  for (double hz : {300.0, 1000.0, 3000.0}) {
    FeatureMatrix f = mel_features_at_hop(tone(hz, 1.0, 16000));
    ASSERT_EQ(f.cols(), 82);
    Eigen::VectorXf mean = f.leftCols(80).colwise().mean();
    int peak;
    mean.maxCoeff(&peak);
    auto centers = mel_band_centers();
    int expected = 0;
    for (int b = 1; b < 80; ++b) {
      if (std::abs(centers[b] - hz) < std::abs(centers[expected] - hz)) expected = b;
    }
    EXPECT_LE(std::abs(peak - expected), 1) << hz << " Hz";
  }
}

TEST(MelFeatures, AlignedToMotionFramesForSeveralDurations) {
  for (double seconds : {0.5, 1.0, 2.37, 5.0, 7.123}) {
    FeatureMatrix f = mel_features(tone(440, seconds, 16000), 30);
    EXPECT_EQ(f.rows(), std::llround(seconds * 30)) << seconds;
  }
}

TEST(MelFeatures, OnsetStrengthRisesAtAClick) {
  Audio a = tone(440, 1.0, 16000, 0.0f);
  for (size_t i = 8000; i < 8400; ++i) a.samples[i] = (i % 2 ? 0.8f : -0.8f);
  auto onset = onset_strength(a);
  int peak = static_cast<int>(std::max_element(onset.begin(), onset.end()) - onset.begin());
  EXPECT_NEAR(peak, 50, 2);  // 0.5 s at a 10 ms hop
}

TEST(AudioFeatures, CacheAnswersTheSecondCall) {
  test::TempDir dir;
  write_wav(dir / "a.wav", tone(500, 1.0, 22050));
  AudioFeatureOptions o;
  o.cache_dir = dir / "cache";
  FeatureMatrix first = audio_features(dir / "a.wav", -1, o);
  ASSERT_TRUE(std::filesystem::exists(o.cache_dir));
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(o.cache_dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  FeatureMatrix second = audio_features(dir / "a.wav", -1, o);
  EXPECT_EQ((first - second).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(first.rows(), 30);
}

TEST(AudioFeatures, RealSpeechFromEspeak) {
  test::TempDir dir;
  auto r = test::run_shell("espeak-ng -w " + (dir / "speech.wav") +
                           " 'Hello there, shall we talk about the weather today?'");
  if (r.exit_code != 0) SA_SKIP_WITHOUT_SETUP("espeak-ng missing: " << r.output);
  Audio a = read_audio(dir / "speech.wav");
  EXPECT_GT(a.duration(), 1.0);
  FeatureMatrix f = audio_features(dir / "speech.wav", -1, {});
  EXPECT_EQ(f.rows(), std::llround(a.duration() * 30));
  // Speech has energy that varies: the log-energy column spans more than 3 nats.
  EXPECT_GT(f.col(80).maxCoeff() - f.col(80).minCoeff(), 3.0f);
}

TEST(AudioFeatures, RealSpeechFixture) {
  std::string path = test::shared_fixture("speech_jfk_16k.wav");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  FeatureMatrix f = audio_features(path, -1, {});
  EXPECT_EQ(f.rows(), 330);  // 11.0 s at 30 fps
}

}  // namespace
}  // namespace sa

namespace sa {
namespace {

TEST(AudioCli, CorruptEmptyAndMissingFilesExit2WithOneLine) {
  test::TempDir dir;
  test::write_text(dir / "junk.wav", "RIFF....WAVEjunkjunkjunk");
  test::write_text(dir / "empty.wav", "");
  for (const char* f : {"junk.wav", "empty.wav", "missing.wav"}) {
    auto r = test::run_shell(test::cli() + " audio features --audio " + (dir / f) + " --out " +
                             (dir / "o.h5"));
    EXPECT_EQ(r.exit_code, 2) << f << ": " << r.output;
    EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(f), std::string::npos) << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "o.h5"));
}

}  // namespace
}  // namespace sa
