// Metric throughput: clips per second for each metric over N two-person clips of 150 frames
// at 30 fps on a 23-joint skeleton (FGD with an untrained extractor of the default shape:
// the cost does not depend on the weights). Run: build/bench/eval_bench [N, default 10000]
#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/runtime.h"
#include "data/motion/motion_ops.h"
#include "eval/fgd.h"
#include "eval/frechet.h"
#include "eval/metrics.h"

namespace sa::eval {
namespace {

Motion random_clip(std::mt19937_64& rng, int J) {
  std::normal_distribution<double> g;
  Motion m;
  for (int j = 0; j < J; ++j) {
    m.skeleton.names.push_back(fmt::format("j{}", j));
    m.skeleton.parents.push_back(j == 0 ? -1 : (j - 1) / 2);
    m.skeleton.offsets.emplace_back(0.05 * g(rng), j == 0 ? 0.9 : 0.1, 0.05 * g(rng));
    m.skeleton.end_sites.emplace_back();
  }
  m.fps = 30;
  m.frames = 150;
  Eigen::Vector3d root(0, 0.9, 0);
  for (int f = 0; f < m.frames; ++f) {
    root += Eigen::Vector3d(0.01 * g(rng), 0, 0.01 * g(rng));
    m.root_positions.push_back(root);
    for (int j = 0; j < J; ++j)
      m.rotations.push_back(Eigen::Quaterniond(
          Eigen::AngleAxisd(0.2 * std::sin(0.1 * f + j), Eigen::Vector3d::UnitX())));
  }
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace
}  // namespace sa::eval

int main(int argc, char** argv) {
  using namespace sa::eval;
  sa::apply_runtime(sa::RuntimeConfig{});  // threads and allocator as every command sets them
  const int N = argc > 1 ? std::atoi(argv[1]) : 10000, J = 23;
  std::mt19937_64 rng(1);
  // A pool of distinct clips reused round-robin (building 2N random motions would dominate).
  std::vector<sa::Motion> pool;
  std::vector<Positions> pos;
  for (int i = 0; i < 64; ++i) {
    pool.push_back(random_clip(rng, J));
    pos.push_back(positions_of(pool.back()));
  }
  std::vector<int> upper, key = {0, 5, 9, 13, 17, 21};
  for (int j = 1; j < 15; ++j) upper.push_back(j);
  const int feet[2] = {19, 22};
  std::vector<double> onsets;
  for (double t = 0.2; t < 5; t += 0.37) onsets.push_back(t);
  std::printf("%d clips of 150 frames, %d joints, two people per clip\n\n", N, J);
  std::printf("| metric | seconds | clips/s |\n| --- | --- | --- |\n");
  auto row = [&](const char* name, double s) {
    std::printf("| %s | %.3f | %.0f |\n", name, s, N / s);
  };
  double sink = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < N; ++i) sink += beat_align(motion_beats(pos[i % 64], upper, 30), onsets);
  row("BeatAlign", seconds_since(t0));
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < N; ++i)
    sink += dmss(joint_speeds(pos[i % 64], upper), joint_speeds(pos[(i + 1) % 64], upper));
  row("DMSS", seconds_since(t0));
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < N; ++i) sink += foot_skate(pos[i % 64], feet, 30);
  row("foot skate", seconds_since(t0));
  t0 = std::chrono::steady_clock::now();
  Eigen::MatrixXd kin(N, 3 * J);
  for (int i = 0; i < N; ++i) kin.row(i) = kinetic_features(pos[i % 64], 30).transpose();
  Eigen::VectorXd mean = kin.colwise().mean().transpose(), sd = Eigen::VectorXd::Ones(3 * J);
  sink += div_kinetic(kin, mean, sd)[0];
  row("Div_k (kinetic features + all pairs)", seconds_since(t0));
  t0 = std::chrono::steady_clock::now();
  GaussianStats real, gen;
  for (int i = 0; i < N; ++i) {
    real.add(distance_matrices(pos[i % 64], pos[(i + 7) % 64], key));
    gen.add(distance_matrices(pos[i % 64], pos[(i + 3) % 64], key));
  }
  sink += frechet_distance(real, gen);
  row("FDD (real + generated sets)", seconds_since(t0));
  FgdInfo info;
  info.motion_dim = 3 * J + 6;
  FgdExtractor fgd(info);
  t0 = std::chrono::steady_clock::now();
  GaussianStats lr, lg;
  for (int i = 0; i < N; ++i) {
    (i % 2 ? lg : lr).add(fgd.encode(pool[i % 64], Eigen::Vector3d::UnitZ()));
  }
  sink += frechet_distance(lr, lg);
  row("FGD (windows + encoder + FD)", seconds_since(t0));
  std::printf("\n(checksum %.3g)\n", sink);
  return 0;
}
