#include "train/lr_schedule.h"

#include <algorithm>
#include <cmath>

namespace sa {

double learning_rate(const TrainConfig& t, int64_t step, int64_t total) {
  if (t.warmup_steps > 0 && step < t.warmup_steps) return t.lr * double(step + 1) / t.warmup_steps;
  if (t.lr_schedule != "cosine") return t.lr;
  const int64_t span = std::max<int64_t>(1, total - t.warmup_steps);
  const double progress = std::clamp(double(step - t.warmup_steps) / span, 0.0, 1.0);
  return t.lr * 0.5 * (1 + std::cos(M_PI * progress));
}

}  // namespace sa
