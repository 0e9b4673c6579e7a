// The config-driven trainer (paper "Settings"): AdamW at train.lr (warm-up, cosine decay) on the
// diffusion MSE of diffusion.prediction (eps, x0 or v) plus auxiliary losses on x0,
// classifier-free-guidance condition dropout, gradient clipping, optional EMA, validation
// loss, atomic resumable checkpoints and data parallelism over c10d.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "model/denoiser.h"
#include "model/noise_schedule.h"
#include "model/prediction.h"
#include "train/clip_dataset.h"
#include "train/distributed.h"

namespace sa {

struct TrainOptions {
  bool resume = false;  // continue from <run_dir>/checkpoints/last.pt when it exists
};

struct TrainResult {
  int64_t steps = 0;
  double final_loss = 0;
  double val_loss = -1;  // -1 when there is no val split
  std::string last_checkpoint;
};

TrainResult train_model(const Config& config, const std::string& run_dir,
                        const TrainOptions& options, Distributed& dist);

// The seed of a training step: every random draw of step `step` comes from it, so a resumed
// run draws what the uninterrupted one drew.
uint64_t step_seed(int64_t seed, int64_t step);

// The global batch of step `seed`: `count` indices drawn from `pool` without replacement
// (with wrap-around when count exceeds the pool).
std::vector<int64_t> sample_batch(const std::vector<int64_t>& pool, int count, uint64_t seed);

// Mean MSE against the prediction's target (the noise, x0 or v) of `model` over `batches`
// batches of `indices`, with noise and steps drawn from fixed seeds (comparable across calls
// and models of one prediction type). -1 when indices is empty.
double denoising_loss(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                      const ClipDataset& data, const std::vector<int64_t>& indices, int batch_size,
                      int batches, int64_t seed, const at::Device& device);

// The audio feature settings a config asks for (compared with the store's).
std::string expected_audio_features(const Config& config);

}  // namespace sa
