// Denoiser throughput: one forward's time and training samples/s at the small and the paper
// configuration, with achieved GFLOP/s next to a large matmul's (the machine's ceiling)
// measured in the same run. Run: build/bench/model_bench (SA_PROFILE=trace.json: a Chrome trace of
// five training steps; SA_PROFILE_FORWARD=trace.json: of five forwards)
#include <benchmark/benchmark.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>
#include <cstdlib>

#include "core/config.h"
#include "core/fs_util.h"
#include "core/runtime.h"
#include "model/denoiser.h"
#include "model/noise_schedule.h"
#include "train/fused_adamw.h"

namespace sa {
namespace {

constexpr int64_t kFrames = 150;
constexpr int kMotionDim = 3 * 48 + 6;  // InterAct's 48 joints
constexpr int kAudioDim = 82;           // mel features

ModelConfig small_config() {
  ModelConfig m;
  m.hidden = 128;
  m.blocks = 2;
  m.heads = 4;
  m.ff_mult = 2;
  return m;
}

void BM_Matmul(benchmark::State& state) {
  const int64_t n = state.range(0);
  auto a = torch::randn({n, n}), b = torch::randn({n, n});
  for (auto _ : state) benchmark::DoNotOptimize(torch::matmul(a, b));
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * n * n * n * 1e-9 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Matmul)->Arg(2048)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void run_forward(benchmark::State& state, const ModelConfig& m, int64_t batch) {
  DenoiserOptions o{kMotionDim, kAudioDim, m};
  Denoiser d(o);
  d->eval();
  torch::NoGradGuard no_grad;
  auto x = torch::randn({batch, kFrames, kMotionDim});
  auto t = torch::randint(1000, {batch}, torch::kLong);
  auto a = torch::randn({batch, kFrames, kAudioDim}), p = torch::randn({batch, kFrames, kAudioDim});
  auto s = torch::zeros({batch, kFrames}, torch::kLong);
  for (int i = 0; i < 2; ++i) d(x, t, a, p, s);  // warm-up, as bench/python_twin.py
  if (const char* trace = std::getenv("SA_PROFILE_FORWARD")) {
    torch::autograd::profiler::RecordProfile guard(trace);
    for (int i = 0; i < 5; ++i) d(x, t, a, p, s);
  }
  for (auto _ : state) benchmark::DoNotOptimize(d(x, t, a, p, s));
  state.counters["GFLOP/s"] =
      benchmark::Counter(denoiser_forward_flops(o, batch, kFrames) * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
  state.counters["params_M"] = parameter_count(*d) / 1e6;
}

void run_train_step(benchmark::State& state, const ModelConfig& m, int64_t batch) {
  DenoiserOptions o{kMotionDim, kAudioDim, m};
  Denoiser d(o);
  FusedAdamW opt(d->parameters(), torch::optim::AdamWOptions(1e-4));  // as train
  NoiseSchedule schedule(DiffusionConfig{});
  auto x0 = torch::randn({batch, kFrames, kMotionDim});
  auto a = torch::randn({batch, kFrames, kAudioDim}), p = torch::randn({batch, kFrames, kAudioDim});
  auto s = torch::zeros({batch, kFrames}, torch::kLong);
  auto step = [&] {
    auto t = torch::randint(1000, {batch}, torch::kLong);
    auto noise = torch::randn_like(x0);
    auto loss = torch::mse_loss(d(schedule.q_sample(x0, t, noise), t, a, p, s), noise);
    opt.zero_grad();
    loss.backward();
    opt.step();
  };
  // Warm-up, as bench/python_twin.py: the first step allocates AdamW's state (1.5 GB at the
  // paper's size) and faults its pages in.
  for (int i = 0; i < 2; ++i) step();
  if (std::getenv("SA_PROFILE")) {
    torch::autograd::profiler::RecordProfile guard(std::getenv("SA_PROFILE"));
    for (int i = 0; i < 5; ++i) step();
  }
  for (auto _ : state) step();
  state.counters["samples/s"] =
      benchmark::Counter(double(batch) * state.iterations(), benchmark::Counter::kIsRate);
  // Forward + backward ~ 3 forwards.
  state.counters["GFLOP/s"] =
      benchmark::Counter(3 * denoiser_forward_flops(o, batch, kFrames) * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
}

// One optimizer step at the paper's size (191M parameters, gradients set): LibTorch's AdamW
// against the trainer's FusedAdamW (train/fused_adamw.h).
template <typename Optimizer>
void BM_AdamWPaper(benchmark::State& state) {
  Denoiser d(DenoiserOptions{kMotionDim, kAudioDim, ModelConfig{}});
  for (auto& p : d->parameters()) p.mutable_grad() = torch::randn_like(p) * 1e-3;
  Optimizer opt(d->parameters(), torch::optim::AdamWOptions(1e-4).weight_decay(0.01));
  for (int i = 0; i < 2; ++i) opt.step();
  for (auto _ : state) opt.step();
}
BENCHMARK_TEMPLATE(BM_AdamWPaper, torch::optim::AdamW)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_TEMPLATE(BM_AdamWPaper, FusedAdamW)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_ForwardSmall(benchmark::State& s) { run_forward(s, small_config(), 16); }
void BM_ForwardPaper(benchmark::State& s) { run_forward(s, ModelConfig{}, 2); }
void BM_TrainStepSmall(benchmark::State& s) { run_train_step(s, small_config(), 16); }
void BM_TrainStepPaper(benchmark::State& s) { run_train_step(s, ModelConfig{}, 2); }
BENCHMARK(BM_ForwardSmall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForwardPaper)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_TrainStepSmall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainStepPaper)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace sa

int main(int argc, char** argv) {
  sa::apply_runtime(sa::RuntimeConfig{});  // threads and allocator as every command sets them
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
