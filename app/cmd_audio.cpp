// `socialagent audio features --audio X.wav [--channel N] [--wavlm DIR] --out X.h5`.
#include <fmt/format.h>

#include <cstdio>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_features.h"
#include "data/dataset/hdf5_file.h"

namespace sa::app {
namespace {

int parse_int(const std::string& option, const std::string& text) {
  char* end = nullptr;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') {
    throw UsageError(
        fmt::format("audio features: --{}: expected an integer, got '{}'", option, text));
  }
  return static_cast<int>(v);
}

int audio_features_cmd(const Words& words) {
  Args args(words,
            {{"audio", true, false, "the audio file (WAV, FLAC, ...)"},
             {"channel", true, false, "the channel of a multi-channel file (default: the mean)"},
             {"wavlm", true, false,
              "a WavLM folder (config.json + model.safetensors); default: mel features"},
             {"layer", true, false, "the WavLM layer (default: the last)"},
             {"fps", true, false, "the frame rate (default 30)"},
             {"out", true, false, "the HDF5 file to write (dataset 'features' [frames, A])"}},
            {}, "audio features");
  if (args.print_help("Computes one audio file's features at the motion frame rate.\n")) return 0;
  AudioFeatureOptions o;
  if (args.has("wavlm")) {
    o.kind = "wavlm";
    o.wavlm_dir = args.get("wavlm");
  }
  if (args.has("layer")) o.wavlm_layer = parse_int("layer", args.get("layer"));
  if (args.has("fps")) o.fps = parse_int("fps", args.get("fps"));
  if (o.fps <= 0) throw UsageError("audio features: --fps: must be > 0");
  int channel = args.has("channel") ? parse_int("channel", args.get("channel")) : -1;
  FeatureMatrix f = audio_features(args.require("audio"), channel, o);
  std::string out = args.require("out");
  write_atomic_with(out, [&](const std::string& tmp) {
    h5::File file(tmp, 'w');
    file.write("features", std::vector<float>(f.data(), f.data() + f.size()),
               {static_cast<hsize_t>(f.rows()), static_cast<hsize_t>(f.cols())});
    file.write_attr("fps", static_cast<int64_t>(o.fps));
    file.write_attr("audio_features", audio_feature_settings(o));
    file.write_attr("source", args.get("audio"));
  });
  log::info("wrote {}: {} frames x {} features at {} fps", out, f.rows(), f.cols(), o.fps);
  return 0;
}

}  // namespace

int cmd_audio(const Words& words) {
  if (words.empty() || words[0] == "--help" || words[0] == "-h") {
    std::fputs(
        "usage: socialagent audio features --audio X.wav [--channel N] [--wavlm DIR] --out X.h5\n",
        stdout);
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "features") return audio_features_cmd(Words(words.begin() + 1, words.end()));
  throw UsageError("audio: unknown action '" + words[0] + "' (features)");
}

}  // namespace sa::app
