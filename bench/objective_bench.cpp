// Training throughput of each objective on the small model (batch 16, 150 frames, the
// synthetic corpus' 21-joint skeleton): the plain diffusion loss of eps, x0 and v, and x0 with
// each auxiliary loss, so the cost of forward kinematics in the loss is on the table.
// Run alone (OpenMP threads spin): build/bench/objective_bench [seconds per row, default 3]
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "core/runtime.h"
#include "data/dataset/synthetic.h"
#include "data/motion/joint_sets.h"
#include "model/denoiser.h"
#include "model/prediction.h"
#include "train/losses.h"

namespace sa {
namespace {

constexpr int64_t kBatch = 16, kFrames = 150, kAudioDim = 82;

struct Row {
  const char* name;
  Prediction prediction;
  TrainConfig weights;
};

double samples_per_s(const Row& row, double seconds) {
  Skeleton sk = synthetic_skeleton();
  const int D = 3 * sk.size() + 6;
  ModelConfig m;
  m.hidden = 128, m.blocks = 2, m.heads = 4, m.ff_mult = 2;
  torch::manual_seed(0);
  Denoiser model(DenoiserOptions{D, int(kAudioDim), m});
  torch::optim::AdamW opt(model->parameters(), torch::optim::AdamWOptions(1e-4));
  NoiseSchedule schedule(DiffusionConfig{});
  AuxLossContext ctx;
  ctx.skeleton = sk;
  ctx.mean = torch::zeros({D});
  ctx.std = torch::ones({D}) * 0.1;
  JointSets js = joint_sets(sk);
  ctx.foot[0] = js.foot[0], ctx.foot[1] = js.foot[1];
  auto x0 = torch::randn({kBatch, kFrames, D});
  auto a = torch::randn({kBatch, kFrames, kAudioDim}),
       p = torch::randn({kBatch, kFrames, kAudioDim});
  auto st = torch::zeros({kBatch, kFrames}, torch::kLong);
  const bool aux = any_aux_loss(row.weights);
  auto step = [&] {
    auto noise = torch::randn_like(x0);
    auto t = torch::randint(1000, {kBatch}, torch::kLong);
    auto x_t = schedule.q_sample(x0, t, noise);
    auto out = model(x_t, t, a, p, st);
    auto loss = torch::mse_loss(out, prediction_target(schedule, row.prediction, x0, noise, t));
    if (aux)
      loss = loss + aux_losses(from_prediction(schedule, row.prediction, x_t, t, out).x0, x0, ctx,
                               row.weights)
                        .total;
    opt.zero_grad();
    loss.backward();
    opt.step();
  };
  step();  // warm-up
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  int steps = 0;
  while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) step(), ++steps;
  return steps * kBatch / std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace
}  // namespace sa

int main(int argc, char** argv) {
  using namespace sa;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  apply_runtime(RuntimeConfig{});  // threads and allocator as every command sets them
  auto with = [](auto set) {
    TrainConfig t;
    set(t);
    return t;
  };
  const Row rows[] = {
      {"eps", Prediction::kEps, {}},
      {"x0", Prediction::kX0, {}},
      {"v", Prediction::kV, {}},
      {"x0 + velocity", Prediction::kX0, with([](TrainConfig& t) { t.loss_velocity = 1; })},
      {"x0 + root consistency", Prediction::kX0,
       with([](TrainConfig& t) { t.loss_root_consistency = 1; })},
      {"x0 + fk", Prediction::kX0, with([](TrainConfig& t) { t.loss_fk = 1; })},
      {"x0 + foot", Prediction::kX0, with([](TrainConfig& t) { t.loss_foot = 1; })},
      {"x0 + all four", Prediction::kX0, with([](TrainConfig& t) {
         t.loss_velocity = t.loss_fk = t.loss_foot = t.loss_root_consistency = 1;
       })},
  };
  samples_per_s(rows[0], 1.0);  // warm-up: the first row would pay for the allocator and caches
  std::printf("| objective | samples/s | relative to eps |\n|---|---|---|\n");
  double base = 0;
  for (const Row& r : rows) {
    double s = samples_per_s(r, seconds);
    if (base == 0) base = s;
    std::printf("| %s | %.1f | %.2f |\n", r.name, s, s / base);
    std::fflush(stdout);
  }
  std::printf("small model, batch %lld x %lld frames, %d threads\n", (long long)kBatch,
              (long long)kFrames, at::get_num_threads());
  return 0;
}
