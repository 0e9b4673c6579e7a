#include "data/audio/wavlm/wavlm_features.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "data/audio/mel_features.h"

namespace sa {

FeatureMatrix wavlm_hidden_states(WavLMModel& model, const Audio& audio,
                                  const WavLMFeatureOptions& o) {
  const WavLMConfig& c = model->config();
  if (audio.sample_rate != 16000) throw std::invalid_argument("WavLM needs 16 kHz audio");
  if (o.layer < -1 || o.layer > c.num_hidden_layers) {
    throw InputError(fmt::format("audio.wavlm_layer: expected -1 or 0..{}, got {}",
                                 c.num_hidden_layers, o.layer));
  }
  const int layer = o.layer < 0 ? c.num_hidden_layers : o.layer;
  const int64_t S = c.total_stride(), n = static_cast<int64_t>(audio.samples.size());
  const int64_t total = encoder_frames(c, n);
  const int64_t core = std::max<int64_t>(1, std::llround(o.chunk_seconds * 16000 / S)) * S;
  const int64_t overlap = std::max<int64_t>(0, std::llround(o.overlap_seconds * 16000 / S)) * S;
  const int64_t receptive = c.conv_kernel[0] * S / c.conv_stride[0];  // samples one frame sees
  FeatureMatrix out(total, c.hidden_size);
  torch::NoGradGuard no_grad;
  for (int64_t start = 0; start / S < total; start += core) {
    const int64_t a = std::max<int64_t>(0, start - overlap);
    const int64_t b = std::min<int64_t>(n, start + core + overlap + receptive);
    auto wave =
        torch::from_blob(const_cast<float*>(audio.samples.data()) + a, {1, b - a}, torch::kFloat32);
    auto h = model->hidden_states(wave, layer)[layer][0].contiguous();  // [T_chunk, H]
    const int64_t first = start / S, last = std::min<int64_t>(total, (start + core) / S);
    const int64_t offset = a / S;
    for (int64_t f = first; f < last; ++f) {
      int64_t j = std::min<int64_t>(f - offset, h.size(0) - 1);
      std::memcpy(out.row(f).data(), h[j].data_ptr<float>(), sizeof(float) * c.hidden_size);
    }
  }
  return out;
}

FeatureMatrix wavlm_features(WavLMModel& model, const Audio& audio, double fps,
                             const WavLMFeatureOptions& o) {
  FeatureMatrix h = wavlm_hidden_states(model, audio, o);
  const int frames = aligned_frames(audio.duration(), fps);
  if (h.rows() == 0) return FeatureMatrix::Zero(frames, model->config().hidden_size);
  double rate = 16000.0 / model->config().total_stride();
  return resample_rows(h, rate, frames, fps);
}

}  // namespace sa
