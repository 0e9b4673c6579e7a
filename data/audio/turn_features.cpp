#include "data/audio/turn_features.h"

#include <algorithm>
#include <cmath>

namespace sa {
namespace {

// A frame's level (dBFS): the RMS of its n samples from their sum of squares.
double frame_level_db(double sum_squares, int64_t n) {
  return 10 * std::log10(sum_squares / std::max<int64_t>(1, n) + 1e-12);
}

}  // namespace

std::vector<float> voice_activity(const Audio& audio, double fps, double loud_db) {
  const int frames = static_cast<int>(std::lround(audio.duration() * fps));
  std::vector<float> out(std::max(0, frames), 0.0f);
  if (frames <= 0 || audio.sample_rate <= 0) return out;
  // Each frame's level (dBFS): the RMS over the frame's own samples.
  std::vector<double> db(frames);
  const double per_frame = audio.sample_rate / fps;
  for (int f = 0; f < frames; ++f) {
    const size_t a = static_cast<size_t>(f * per_frame);
    const size_t b = std::min(audio.samples.size(), static_cast<size_t>((f + 1) * per_frame));
    double sum = 0;
    for (size_t i = a; i < b; ++i) sum += double(audio.samples[i]) * audio.samples[i];
    db[f] = frame_level_db(sum, static_cast<int64_t>(b - a));
  }
  // The loud level: the 98th percentile of the frames' levels.
  if (std::isnan(loud_db)) {
    std::vector<double> sorted = db;
    const size_t q = static_cast<size_t>(0.98 * (sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + q, sorted.end());
    loud_db = sorted[q];
  }
  const double threshold = std::max(loud_db - kTurnBelowDb, kTurnFloorDbfs);
  for (int f = 0; f < frames; ++f) out[f] = db[f] > threshold ? 1.0f : 0.0f;
  // Short silences inside speech (between words) are speech.
  const int gap = static_cast<int>(std::lround(kTurnGapS * fps));
  int last = -1;
  for (int f = 0; f < frames; ++f) {
    if (out[f] == 0.0f) continue;
    if (last >= 0 && f - last - 1 <= gap)
      for (int g = last + 1; g < f; ++g) out[g] = 1.0f;
    last = f;
  }
  return out;
}

FeatureMatrix turn_features_from_activity(const std::vector<float>& active, double fps, bool bank) {
  const int frames = static_cast<int>(active.size());
  FeatureMatrix out = FeatureMatrix::Zero(frames, turn_feature_dim(bank));
  // Seconds: the current stretch; since its end (-1: none yet); since the last end of any
  // stretch, running on through the speech after it (-1: none yet).
  double run = 0, since = -1, since_end = -1;
  for (int f = 0; f < frames; ++f) {
    const bool ended = f > 0 && active[f - 1] > 0.5f && active[f] <= 0.5f;
    if (ended) since_end = 0;
    if (since_end >= 0) since_end += 1 / fps;
    if (active[f] > 0.5f) {
      run += 1 / fps;
      since = 0;
    } else {
      if (run > 0 || since >= 0) since += 1 / fps;
      run = 0;
    }
    out(f, 0) = active[f] > 0.5f ? 1.0f : 0.0f;
    out(f, 1) = static_cast<float>(std::min(1.0, run / kTurnCapS));
    out(f, 2) = since < 0 ? 1.0f : static_cast<float>(std::min(1.0, since / kTurnCapS));
    for (int b = 0; bank && b < kTurnBank && since_end > 0; ++b) {
      const double z = (since_end - (b + 0.5) * kTurnBankStepS) / kTurnBankWidthS;
      out(f, 3 + b) = static_cast<float>(std::exp(-0.5 * z * z));
    }
  }
  return out;
}

FeatureMatrix turn_features(const Audio& audio, double fps, bool bank, double loud_db) {
  return turn_features_from_activity(voice_activity(audio, fps, loud_db), fps, bank);
}

LoudLevel::LoudLevel(int sample_rate, double fps)
    : per_frame_(sample_rate / fps), bins_(static_cast<size_t>(-kLowDb / kBinDb) + 300, 0) {}

void LoudLevel::feed(const float* samples, size_t n) {
  for (size_t i = 0; i < n; ++i, ++fed_) {
    // The frame's bounds as voice_activity's: [f * per_frame, (f + 1) * per_frame), truncated.
    while (fed_ >= static_cast<int64_t>((frame_ + 1) * per_frame_)) {
      const int64_t a = static_cast<int64_t>(frame_ * per_frame_),
                    b = static_cast<int64_t>((frame_ + 1) * per_frame_);
      const double level = frame_level_db(sum_, b - a);
      const int64_t bin = std::clamp<int64_t>(std::llround((level - kLowDb) / kBinDb), 0,
                                              static_cast<int64_t>(bins_.size()) - 1);
      ++bins_[bin];
      ++count_;
      sum_ = 0;
      ++frame_;
    }
    sum_ += double(samples[i]) * samples[i];
  }
}

double LoudLevel::db() const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  // The level at index floor(0.98 (n - 1)) of the sorted frames, as voice_activity takes it.
  const int64_t rank = static_cast<int64_t>(0.98 * (count_ - 1));
  int64_t seen = 0;
  for (size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen > rank) return kLowDb + b * kBinDb;
  }
  return kLowDb + (bins_.size() - 1) * kBinDb;
}

}  // namespace sa
