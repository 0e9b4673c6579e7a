// The checkpoint format: what a trained model is (meta: sizes, skeleton, frame rate, feature
// normalisation, the resolved config; the trained and EMA weights) and how to read it for
// sampling. The trainer writes it with its optimiser and RNG states (train/checkpoint.h).
#pragma once

#include <torch/serialize/archive.h>

#include <string>

#include "core/config.h"
#include "data/dataset/clip_store.h"
#include "model/denoiser.h"

namespace sa {

struct CheckpointMeta {
  int64_t step = 0;
  int motion_dim = 0;
  int audio_dim = 0;
  std::string config_yaml;                     // the resolved config of the run
  std::string audio_features;                  // the store's audio feature settings
  StoreMeta store;                             // skeleton, fps and clip length of the training data
  std::vector<float> motion_mean, motion_std;  // [D] the feature normalisation
};

// Writes the meta's keys into an archive the caller completes and saves.
void write_checkpoint_meta(torch::serialize::OutputArchive& archive, const CheckpointMeta& meta);

// Opens a checkpoint file; throws InputError naming it when it is missing or unreadable.
torch::serialize::InputArchive open_checkpoint(const std::string& path);

// The meta of an opened checkpoint, its sizes checked against each other (joints, parents,
// offsets, feature width, normalisation). Throws InputError naming `path`.
CheckpointMeta read_checkpoint_meta(torch::serialize::InputArchive& archive,
                                    const std::string& path);
// Only the meta (e.g. to check a checkpoint against a store before loading weights).
CheckpointMeta read_checkpoint_meta(const std::string& path);

// Loads the archive's key `key` ("model" or "ema") into `model`; throws InputError naming
// `path` when the weights do not fit it.
void load_checkpoint_weights(torch::serialize::InputArchive& archive, const char* key,
                             Denoiser& model, const std::string& path);

// A trained model ready to sample: its meta, its own config (model and diffusion settings as
// trained), and the weights to sample with. The file is read once.
struct TrainedModel {
  CheckpointMeta meta;
  Config config;  // parsed from meta.config_yaml
  Denoiser model{nullptr};
  bool ema = false;  // the EMA weights were loaded (else the trained ones)
};
// `prefer_ema`: the EMA weights when the checkpoint has them (infer.use_ema).
TrainedModel load_trained_model(const std::string& path, bool prefer_ema);

// Throws InputError naming both files when the checkpoint was trained on another skeleton,
// feature layout, audio features or frame rate than the store's.
void check_checkpoint_fits_store(const CheckpointMeta& meta, const std::string& checkpoint,
                                 const StoreMeta& store, const std::string& store_path);

}  // namespace sa
