#include "data/audio/audio_features.h"

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <map>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_io.h"
#include "data/audio/mel_features.h"
#include "data/audio/turn_features.h"
#include "data/audio/wavlm/wavlm_config.h"
#include "data/audio/wavlm/wavlm_features.h"

namespace sa {
namespace {

constexpr int kCacheVersion = 1;

std::string cache_path(const std::string& path, int channel, const AudioFeatureOptions& o) {
  std::string key =
      fmt::format("{}|v{}|{}|sr{}|fps{}|ch{}", sha256_hex(read_file(path)), kCacheVersion,
                  audio_feature_settings(o), o.sample_rate, o.fps, channel);
  return o.cache_dir + "/" + sha256_hex(key).substr(0, 32) + ".f32";
}

bool load_cached(const std::string& file, FeatureMatrix& out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  std::string bytes = read_file(file);
  int64_t dims[2];
  if (bytes.size() < sizeof(dims)) return false;
  std::memcpy(dims, bytes.data(), sizeof(dims));
  if (dims[0] < 0 || dims[1] <= 0 ||
      bytes.size() != sizeof(dims) + sizeof(float) * static_cast<size_t>(dims[0] * dims[1])) {
    return false;
  }
  out.resize(dims[0], dims[1]);
  std::memcpy(out.data(), bytes.data() + sizeof(dims), sizeof(float) * out.size());
  return true;
}

void store_cached(const std::string& file, const FeatureMatrix& m) {
  int64_t dims[2] = {m.rows(), m.cols()};
  std::string bytes(reinterpret_cast<const char*>(dims), sizeof(dims));
  bytes.append(reinterpret_cast<const char*>(m.data()), sizeof(float) * m.size());
  write_file_atomic(file, bytes);
}

// One loaded model per weights folder for the life of the process.
WavLMModel& cached_wavlm(const std::string& dir) {
  static std::map<std::string, WavLMModel> models;
  auto it = models.find(dir);
  if (it == models.end()) it = models.emplace(dir, load_wavlm(dir)).first;
  return it->second;
}

}  // namespace

AudioFeatureOptions audio_feature_options(const AudioConfig& audio, double fps) {
  AudioFeatureOptions o;
  o.kind = audio.features;
  o.wavlm_dir = audio.wavlm_dir;
  o.wavlm_layer = audio.wavlm_layer;
  o.sample_rate = audio.sample_rate;
  o.fps = fps;
  o.turn = audio.turn_features;
  o.turn_bank = audio.turn_bank;
  return o;
}

int audio_feature_dim(const AudioFeatureOptions& o) {
  const int turn = o.turn ? turn_feature_dim(o.turn_bank) : 0;
  if (o.kind == "mel") return mel_feature_dim() + turn;
  if (o.kind == "wavlm") return read_wavlm_config(o.wavlm_dir).hidden_size + turn;
  throw InputError(fmt::format("audio.features: unknown kind '{}'", o.kind));
}

std::string audio_feature_settings(const AudioFeatureOptions& o) {
  const std::string turn = !o.turn ? "" : o.turn_bank ? "+turn+end-bank" : "+turn";
  if (o.kind != "wavlm") return o.kind + turn;
  std::string weights = o.wavlm_dir + "/model.safetensors";
  std::error_code ec;
  auto size = std::filesystem::file_size(weights, ec);
  return fmt::format("wavlm:layer={}:weights={}:{}{}", o.wavlm_layer,
                     std::filesystem::weakly_canonical(weights, ec).string(), ec ? 0 : size, turn);
}

FeatureMatrix audio_features(const std::string& path, int channel, const AudioFeatureOptions& o) {
  std::string cached = o.cache_dir.empty() ? "" : cache_path(path, channel, o);
  FeatureMatrix out;
  if (!cached.empty() && load_cached(cached, out)) {
    log::debug("audio features of {} from the cache", path);
    return out;
  }
  out = audio_features(read_audio(path, channel), o);
  if (!cached.empty()) store_cached(cached, out);
  return out;
}

namespace {

FeatureMatrix with_turn_features(FeatureMatrix f, const Audio& audio,
                                 const AudioFeatureOptions& o) {
  if (!o.turn) return f;
  const FeatureMatrix turn = turn_features(audio, o.fps, o.turn_bank);
  const Eigen::Index w = turn.cols();
  FeatureMatrix out = FeatureMatrix::Zero(f.rows(), f.cols() + w);
  out.leftCols(f.cols()) = f;
  const Eigen::Index n = std::min(f.rows(), turn.rows());
  out.block(0, f.cols(), n, w) = turn.topRows(n);
  // A frame past the turn features' last (rounding): the last one's values.
  for (Eigen::Index r = n; r < f.rows() && n > 0; ++r)
    out.block(r, f.cols(), 1, w) = turn.row(n - 1);
  return out;
}

FeatureMatrix base_features(const Audio& audio, const AudioFeatureOptions& o) {
  if (o.kind == "wavlm") {
    WavLMFeatureOptions w;
    w.layer = o.wavlm_layer;
    return wavlm_features(cached_wavlm(o.wavlm_dir), resample_audio(audio, 16000), o.fps, w);
  }
  if (o.kind == "mel") {
    MelOptions mel;
    mel.sample_rate = o.sample_rate;
    mel.f_max = o.sample_rate / 2.0;
    return mel_features(resample_audio(audio, o.sample_rate), o.fps, mel);
  }
  audio_feature_dim(o);  // throws for an unknown kind
  return {};
}

}  // namespace

FeatureMatrix audio_features(const Audio& audio, const AudioFeatureOptions& o) {
  return with_turn_features(base_features(audio, o), audio, o);
}

}  // namespace sa
