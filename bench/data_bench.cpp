// Data-pipeline throughput: BVH parsing (MB/s), motion features, mirroring and resampling
// (frames/s), mel audio features (real-time factor). Run: build/bench/data_bench
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <string>

#include "data/audio/mel_features.h"
#include "data/audio/wavlm/wavlm_model.h"
#include "data/motion/bvh.h"
#include "data/motion/features.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"

namespace sa {
namespace {

// A 23-joint BVH text of `frames` frames (about 720 bytes a frame: 50 MB at 70,000).
std::string big_bvh(int frames) {
  std::string t =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n";
  const char* names[] = {
      "Spine",       "Spine1",   "Neck",          "Head",     "LeftShoulder", "LeftArm",
      "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm", "RightHand",
      "LeftUpLeg",   "LeftLeg",  "LeftFoot",      "LeftToe",  "RightUpLeg",   "RightLeg",
      "RightFoot",   "RightToe", "LeftEye",       "RightEye"};
  for (const char* n : names) {
    double x = n[0] == 'L' ? 8 : n[0] == 'R' ? -8 : 0;
    t += fmt::format(
        "\tJOINT {}\n\t{{\n\t\tOFFSET {} 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{{\n\t\t\tOFFSET 0 5 0\n\t\t}}\n\t}}\n",
        n, x);
  }
  t += fmt::format("}}\nMOTION\nFrames: {}\nFrame Time: 0.008333\n", frames);
  std::string line;
  for (int f = 0; f < frames; ++f) {
    line.clear();
    for (int c = 0; c < 72; ++c)
      line += fmt::format("{}{:.6f}", c ? " " : "", 40 * std::sin(0.01 * f + c));
    t += line + "\n";
  }
  return t;
}

const std::string& bvh_text() {
  static const std::string text = big_bvh(70000);
  return text;
}

void BM_BvhParse(benchmark::State& state) {
  const std::string& text = bvh_text();
  for (auto _ : state) benchmark::DoNotOptimize(parse_bvh(text));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * text.size());
  state.counters["MB"] = text.size() / 1e6;
}
BENCHMARK(BM_BvhParse)->Unit(benchmark::kMillisecond)->MinTime(2.0);

const Motion& motion() {
  static const Motion m = [] {
    Motion m = bvh_to_motion(parse_bvh(big_bvh(12000)));
    scale_motion(m, 0.01);
    return m;
  }();
  return m;
}

void BM_MotionFeatures(benchmark::State& state) {
  const Motion& m = motion();
  for (auto _ : state) benchmark::DoNotOptimize(motion_to_features(m));
  state.SetItemsProcessed(state.iterations() * m.frames);
}
BENCHMARK(BM_MotionFeatures)->Unit(benchmark::kMillisecond);

void BM_BvhToMotion(benchmark::State& state) {
  Bvh bvh = parse_bvh(big_bvh(12000));
  for (auto _ : state) benchmark::DoNotOptimize(bvh_to_motion(bvh));
  state.SetItemsProcessed(state.iterations() * bvh.frames);
}
BENCHMARK(BM_BvhToMotion)->Unit(benchmark::kMillisecond);

void BM_Mirror(benchmark::State& state) {
  const Motion& m = motion();
  MirrorPlan plan = plan_mirror(m.skeleton);
  for (auto _ : state) benchmark::DoNotOptimize(mirror_motion(m, plan));
  state.SetItemsProcessed(state.iterations() * m.frames);
}
BENCHMARK(BM_Mirror)->Unit(benchmark::kMillisecond);

void BM_Resample120To30(benchmark::State& state) {
  const Motion& m = motion();
  for (auto _ : state) benchmark::DoNotOptimize(resample(m, 30));
  state.SetItemsProcessed(state.iterations() * m.frames);
}
BENCHMARK(BM_Resample120To30)->Unit(benchmark::kMillisecond);

void BM_MelFeatures(benchmark::State& state) {
  Audio a;
  a.samples.resize(16000 * 60);
  for (size_t i = 0; i < a.samples.size(); ++i)
    a.samples[i] = 0.3f * std::sin(0.07 * i) * std::sin(1e-4 * i);
  for (auto _ : state) benchmark::DoNotOptimize(mel_features(a, 30));
  // Real-time factor: seconds of compute per second of audio.
  state.counters["rtf"] = benchmark::Counter(
      state.iterations() * 60.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MelFeatures)->Unit(benchmark::kMillisecond);

// WavLM Base (random weights: the cost does not depend on their values), 4 s of audio.
void BM_WavLMBase(benchmark::State& state) {
  WavLMModel model{WavLMConfig{}};
  model->eval();
  torch::NoGradGuard no_grad;
  auto wave = torch::randn({1, 16000 * 4});
  for (auto _ : state) benchmark::DoNotOptimize(model->hidden_states(wave));
  state.counters["rtf"] = benchmark::Counter(
      state.iterations() * 4.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WavLMBase)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace sa

BENCHMARK_MAIN();
