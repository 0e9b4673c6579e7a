// Training checkpoints: weights, optimiser state, EMA weights, step, RNG states and the
// resolved config, written atomically (temporary file + rename).
#pragma once

#include <torch/optim/adamw.h>

#include <optional>
#include <string>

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

void save_checkpoint(const std::string& path, const CheckpointMeta& meta, Denoiser& model,
                     torch::optim::AdamW& optimizer, Denoiser* ema);

// Restores into existing objects; returns the saved meta. Throws InputError naming the file.
CheckpointMeta load_checkpoint(const std::string& path, Denoiser& model,
                               torch::optim::AdamW* optimizer, Denoiser* ema);

// The weights to sample with: the EMA weights when `prefer_ema` and the checkpoint has them,
// else the trained ones. Returns true when the EMA weights were loaded.
bool load_sampling_weights(const std::string& path, Denoiser& model, bool prefer_ema);

// Only the meta (to build a model of the right shape before loading). Its sizes are checked
// against each other (joints, parents, offsets, feature width, normalisation).
CheckpointMeta read_checkpoint_meta(const std::string& path);

// Throws InputError naming both files when the checkpoint was trained on another skeleton,
// feature layout, audio features or frame rate than the store's.
void check_checkpoint_fits_store(const CheckpointMeta& meta, const std::string& checkpoint,
                                 const StoreMeta& store, const std::string& store_path);

}  // namespace sa
