#include "data/audio/mel_features.h"

#include <torch/torch.h>

#include <cmath>

namespace sa {
namespace {

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

// Triangular filters [n_mels, n_fft/2 + 1] on the HTK mel scale.
torch::Tensor mel_filterbank(const MelOptions& o) {
  const int bins = o.n_fft / 2 + 1;
  std::vector<double> edges(o.n_mels + 2);
  double lo = hz_to_mel(o.f_min), hi = hz_to_mel(o.f_max);
  for (int i = 0; i < o.n_mels + 2; ++i) edges[i] = mel_to_hz(lo + (hi - lo) * i / (o.n_mels + 1));
  auto fb = torch::zeros({o.n_mels, bins}, torch::kFloat32);
  auto acc = fb.accessor<float, 2>();
  for (int m = 0; m < o.n_mels; ++m) {
    for (int b = 0; b < bins; ++b) {
      double f = double(b) * o.sample_rate / o.n_fft;
      double up = (f - edges[m]) / (edges[m + 1] - edges[m]);
      double down = (edges[m + 2] - f) / (edges[m + 2] - edges[m + 1]);
      acc[m][b] = static_cast<float>(std::max(0.0, std::min(up, down)));
    }
  }
  return fb;
}

}  // namespace

int aligned_frames(double duration, double fps) {
  return static_cast<int>(std::llround(duration * fps));
}

std::vector<double> mel_band_centers(const MelOptions& o) {
  std::vector<double> c(o.n_mels);
  double lo = hz_to_mel(o.f_min), hi = hz_to_mel(o.f_max);
  for (int i = 0; i < o.n_mels; ++i) c[i] = mel_to_hz(lo + (hi - lo) * (i + 1) / (o.n_mels + 1));
  return c;
}

FeatureMatrix mel_features_at_hop(const Audio& audio, const MelOptions& o) {
  torch::NoGradGuard no_grad;
  auto wave = torch::from_blob(const_cast<float*>(audio.samples.data()),
                               {static_cast<int64_t>(audio.samples.size())}, torch::kFloat32);
  if (wave.size(0) < o.n_fft) wave = torch::constant_pad_nd(wave, {0, o.n_fft - wave.size(0)});
  auto window = torch::hann_window(o.win_length, torch::kFloat32);
  auto spec = torch::stft(wave, o.n_fft, o.hop_length, o.win_length, window, /*normalized=*/false,
                          /*onesided=*/true, /*return_complex=*/true);  // [bins, frames]
  auto power = spec.abs().pow(2);
  auto logmel = torch::log(torch::matmul(mel_filterbank(o), power) + 1e-6).t();  // [T, n_mels]
  auto energy = torch::log(power.sum(0) + 1e-6).unsqueeze(1);                    // [T, 1]
  // Onset strength: mean positive log-mel flux from the previous frame (0 at the first).
  auto flux = torch::relu(logmel.slice(0, 1) - logmel.slice(0, 0, -1)).mean(1);
  auto onset = torch::cat({torch::zeros({1}), flux}).unsqueeze(1);
  auto all = torch::cat({logmel, energy, onset}, 1).contiguous();
  FeatureMatrix out(all.size(0), all.size(1));
  std::memcpy(out.data(), all.data_ptr<float>(), sizeof(float) * all.numel());
  return out;
}

FeatureMatrix resample_rows(const FeatureMatrix& rows, double rate_in, int frames, double fps) {
  FeatureMatrix out(frames, rows.cols());
  const int64_t last = rows.rows() - 1;
  for (int i = 0; i < frames; ++i) {
    double t = i / fps * rate_in;
    int64_t k = std::min<int64_t>(static_cast<int64_t>(std::floor(t)), last);
    double a = std::clamp(t - k, 0.0, 1.0);
    int64_t k1 = std::min<int64_t>(k + 1, last);
    out.row(i) = (1.0f - float(a)) * rows.row(k) + float(a) * rows.row(k1);
  }
  return out;
}

FeatureMatrix mel_features(const Audio& audio, double fps, const MelOptions& o) {
  FeatureMatrix hop = mel_features_at_hop(audio, o);
  return resample_rows(hop, double(o.sample_rate) / o.hop_length,
                       aligned_frames(audio.duration(), fps), fps);
}

std::vector<float> onset_strength(const Audio& audio, const MelOptions& o) {
  FeatureMatrix hop = mel_features_at_hop(audio, o);
  std::vector<float> out(hop.rows());
  for (int64_t i = 0; i < hop.rows(); ++i) out[i] = hop(i, hop.cols() - 1);
  return out;
}

}  // namespace sa
