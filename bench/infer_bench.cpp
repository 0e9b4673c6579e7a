// Generation cost: seconds per round and the real-time factor (seconds of compute per second
// of generated motion, a round adding infer.hop frames) at the small and the paper
// configuration, with and without guidance, split into network time and everything else.
// Run: build/bench/infer_bench [--small] [DDIM step counts..., default 20 200]
#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/runtime.h"
#include "infer/guidance.h"
#include "infer/sampler.h"

namespace sa {
namespace {

Skeleton chain_skeleton(int joints) {
  Skeleton s;
  for (int j = 0; j < joints; ++j) {
    s.names.push_back(j == 5 ? "Head" : fmt::format("j{}", j));
    s.parents.push_back(j - 1);
    s.offsets.emplace_back(0, j == 0 ? 0.9 : 0.05, 0);
    s.end_sites.emplace_back();
  }
  return s;
}

void run(const char* name, const ModelConfig& m, bool guided, int steps) {
  const int J = 48, D = 3 * J + 6, A = 82, K = 150;
  Denoiser model(DenoiserOptions{D, A, m});
  model->eval();
  NoiseSchedule schedule{DiffusionConfig{}};
  InferConfig ic;
  ic.ddim.steps = steps;
  Skeleton s = chain_skeleton(J);
  Guidance guidance(s, torch::zeros({D}), torch::ones({D}), Eigen::Vector3d::UnitZ(), ic.guidance,
                    ic.root, ic.post.join_frames, 30.0);
  RoundInput in{torch::randn({2, K, A}), torch::randn({2, K, A}),
                torch::zeros({2, K}, torch::kLong), torch::randn({2, K - ic.ddim.hop, D}),
                std::vector<RoundConstraints>(2)};
  if (guided) {
    for (int f = 80; f < 140; ++f)
      in.constraints[0].head_frames.push_back(f),
          in.constraints[0].head_targets.emplace_back(1, 0, 0);
    in.constraints[1].root = true, in.constraints[1].root_frame = K - 1;
  }
  at::Generator gen = at::detail::createCPUGenerator(1);
  SamplerTiming t;
  const int rounds = 2;
  auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r)
    sample_round(model, schedule, Prediction::kEps, guided ? &guidance : nullptr, ic.ddim, in, gen,
                 &t);
  double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / rounds;
  double round_seconds = ic.ddim.hop / 30.0;
  std::printf("| %-6s | %-8s | %5d | %10.2f | %10.2f | %10.2f | %6.2f |\n", name,
              guided ? "guided" : "none", steps, total, t.network_s / rounds, t.other_s / rounds,
              total / round_seconds);
}

}  // namespace
}  // namespace sa

int main(int argc, char** argv) {
  // The DDIM step counts to compare: the arguments, or the x0 recipe's 20 against the paper's 200.
  // "--small": the small model only (the paper's takes minutes a round at 200 steps here).
  std::vector<int> steps;
  bool paper = true;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--small")
      paper = false;
    else
      steps.push_back(std::atoi(argv[i]));
  }
  if (steps.empty()) steps = {20, 200};
  sa::apply_runtime(sa::RuntimeConfig{});  // threads and allocator as every command sets them
  torch::NoGradGuard no_grad;
  std::printf("| config | guidance | steps | s / round  | network s  | other s    | RTF    |\n");
  std::printf("|--------|----------|-------|------------|------------|------------|--------|\n");
  sa::ModelConfig small;
  small.hidden = 128, small.blocks = 2, small.heads = 4, small.ff_mult = 2;
  for (int n : steps) {
    sa::run("small", small, false, n);
    sa::run("small", small, true, n);
  }
  for (int n : steps) {
    if (!paper) break;
    sa::run("paper", sa::ModelConfig{}, false, n);
    sa::run("paper", sa::ModelConfig{}, true, n);
  }
  std::printf(
      "RTF: seconds of compute per second of motion (a round adds infer.hop = 75 frames = "
      "2.5 s).\n");
  return 0;
}
