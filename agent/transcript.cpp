#include "agent/transcript.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "agent/http.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_io.h"

namespace sa::agent {

Transcript transcribe(const AgentConfig& config, const AudioTrack& audio_a,
                      const AudioTrack& audio_b, const std::string& cache_dir) {
  std::string url = config.asr_base_url;
  while (!url.empty() && url.back() == '/') url.pop_back();
  url += "/audio/transcriptions";
  std::vector<std::string> headers;
  if (const char* key = std::getenv(config.api_key_env.c_str()))
    headers.push_back(std::string("Authorization: Bearer ") + key);
  Transcript t;
  const AudioTrack tracks[2] = {audio_a, audio_b};
  for (int p = 0; p < 2; ++p) {
    const AudioTrack& track = tracks[p];
    // A whole file as it is; one channel of it as a mono WAV of that channel.
    const std::string bytes =
        track.channel < 0 ? read_file(track.path) : encode_wav(read_audio(track));
    std::string upload_name = std::filesystem::path(track.path).filename().string();
    if (track.channel >= 0)
      upload_name = std::filesystem::path(track.path).stem().string() +
                    fmt::format("_channel{}.wav", track.channel);
    const std::string key = sha256_hex(config.asr_model + "\n" + bytes);
    const std::string cached = cache_dir.empty() ? "" : cache_dir + "/asr_" + key + ".json";
    std::string body;
    if (!cached.empty() && std::filesystem::is_regular_file(cached)) {
      body = read_file(cached);
    } else {
      std::vector<MultipartField> fields = {{"file", bytes, upload_name, "audio/wav"},
                                            {"model", config.asr_model, "", ""},
                                            {"response_format", "verbose_json", "", ""},
                                            {"timestamp_granularities[]", "word", "", ""}};
      HttpResponse r = http_post_multipart(url, fields, headers,
                                           HttpOptions{config.timeout_s, config.connect_timeout_s});
      if (r.status != 200) {
        throw InputError(fmt::format("{}: transcription of {} failed: {}", url, track.name(),
                                     r.status ? fmt::format("HTTP {}", r.status) : r.error));
      }
      body = r.body;
    }
    try {
      auto j = nlohmann::json::parse(body);
      for (const auto& w : j.at("words"))
        t.words.push_back({p, w.at("word").get<std::string>(), w.at("start").get<double>(),
                           w.at("end").get<double>()});
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}: the transcription of {} has no word list ({})", url,
                                   track.name(), e.what()));
    }
    if (!cached.empty()) write_file_atomic(cached, body);
    log::info("transcribed {}: {} words", track.name(),
              std::count_if(t.words.begin(), t.words.end(),
                            [p](const Word& w) { return w.speaker == p; }));
  }
  t.sort();
  return t;
}

Transcript obtain_transcript(const AgentConfig& config, const std::string& path,
                             const AudioTrack& audio_a, const AudioTrack& audio_b,
                             const std::string& cache_dir) {
  if (!path.empty()) return read_transcript(path);
  if (!config.asr_base_url.empty()) return transcribe(config, audio_a, audio_b, cache_dir);
  if (audio_a.empty() || audio_b.empty())
    throw InputError("direct: give --transcript, or both audio tracks for voice activity");
  log::warn(
      "no transcript (--transcript) and no transcription endpoint (agent.asr_base_url): the "
      "director works from voice activity in the two tracks (who speaks when), without words");
  return voice_activity_transcript(read_audio(audio_a), read_audio(audio_b));
}

}  // namespace sa::agent
