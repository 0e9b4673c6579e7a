// The learning rate of a step (train.lr, train.warmup_steps, train.lr_schedule): linear warm-up
// from lr / warmup_steps to lr, then constant or a half-cosine decay to 0 at total_steps
// (Loshchilov & Hutter 2017, "SGDR", without restarts).
#pragma once

#include <cstdint>

#include "core/config.h"

namespace sa {

// The rate for step `step` (0-based) of `total_steps`.
double learning_rate(const TrainConfig& train, int64_t step, int64_t total_steps);

}  // namespace sa
