// Training checkpoints: the model's checkpoint format (model/checkpoint.h) with what resuming
// needs besides it: the optimiser state and the RNG states. Written atomically (temporary file
// + rename).
#pragma once

#include <torch/optim/adamw.h>

#include <string>

#include "model/checkpoint.h"

namespace sa {

void save_checkpoint(const std::string& path, const CheckpointMeta& meta, Denoiser& model,
                     torch::optim::AdamW& optimizer, Denoiser* ema);

// Restores an opened checkpoint into existing objects: the trained weights, the optimiser and
// EMA weights when given, and the RNG states. Throws InputError naming `path`.
void restore_checkpoint(torch::serialize::InputArchive& archive, const std::string& path,
                        Denoiser& model, torch::optim::AdamW* optimizer, Denoiser* ema);
// Opens, restores and returns the saved meta.
CheckpointMeta load_checkpoint(const std::string& path, Denoiser& model,
                               torch::optim::AdamW* optimizer, Denoiser* ema);

}  // namespace sa
