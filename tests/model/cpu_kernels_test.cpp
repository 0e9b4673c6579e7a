#include "model/cpu_kernels.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "model/denoiser.h"

namespace sa {
namespace {

// Runs `f` with the fast kernels off, restoring the setting.
template <typename F>
auto reference(F f) {
  const bool was = set_cpu_kernels(false);
  auto r = f();
  set_cpu_kernels(was);
  return r;
}

float max_rel(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).abs().max() / b.abs().max().clamp_min(1e-12)).item<float>();
}

TEST(CpuKernels, DenseMatchesLinearWithGradients) {
  torch::manual_seed(0);
  // The small model's shapes and one weight over the 32 MiB block limit ([7680, 1280]).
  for (auto [rows, in, out] :
       {std::tuple<int, int, int>{2400, 128, 384}, {37, 5, 3}, {300, 1280, 7680}}) {
    torch::nn::Linear layer(in, out);
    auto x = torch::randn({rows / 3 + 1, 3, in}, torch::requires_grad());
    auto run = [&] {
      layer->zero_grad();
      x.mutable_grad() = torch::Tensor();
      auto y = dense(layer, x);
      (y * torch::linspace(-1, 1, out)).sum().backward();
      return std::vector<torch::Tensor>{y.detach(), x.grad().clone(), layer->weight.grad().clone(),
                                        layer->bias.grad().clone()};
    };
    auto fast = run(), slow = reference(run);
    EXPECT_EQ(fast[0].sizes(), (std::vector<int64_t>{rows / 3 + 1, 3, out}));
    for (size_t i = 0; i < fast.size(); ++i)
      EXPECT_LT(max_rel(fast[i], slow[i]), 1e-5) << "rows " << rows << " output " << i;
  }
}

TEST(CpuKernels, BatchedMatmulMatchesMatmulWithGradients) {
  torch::manual_seed(1);
  // Attention's shapes: [B, heads, K, d] x [B, heads, d, K], the second a transposed view.
  auto q = torch::randn({3, 4, 150, 32}, torch::requires_grad());
  auto k = torch::randn({3, 4, 150, 32}, torch::requires_grad());
  auto run = [&] {
    q.mutable_grad() = torch::Tensor();
    k.mutable_grad() = torch::Tensor();
    auto s = batched_matmul(q, k.transpose(-1, -2));
    (s * s.detach().sign()).sum().backward();
    return std::vector<torch::Tensor>{s.detach(), q.grad().clone(), k.grad().clone()};
  };
  // ctest gives each test one thread; the products are split over two here as well.
  const int threads = at::get_num_threads();
  for (int n : {1, 2}) {
    at::set_num_threads(n);
    auto fast = run(), slow = reference(run);
    EXPECT_EQ(fast[0].sizes(), (std::vector<int64_t>{3, 4, 150, 150}));
    for (size_t i = 0; i < fast.size(); ++i)
      EXPECT_LT(max_rel(fast[i], slow[i]), 1e-5) << i << " with " << n << " threads";
  }
  at::set_num_threads(threads);
  EXPECT_THROW(batched_matmul(torch::zeros({2, 3, 4}), torch::zeros({3, 4, 5})), c10::Error);
}

TEST(CpuKernels, DenoiserOutputsAndGradientsUnchanged) {
  torch::manual_seed(2);
  ModelConfig m;
  m.hidden = 64;
  m.blocks = 2;
  m.heads = 4;
  m.ff_mult = 2;
  Denoiser d(DenoiserOptions{30, 12, m});
  {  // out of AdaLN-Zero's identity start, so every layer matters
    torch::NoGradGuard g;
    for (auto& p : d->parameters()) p.add_(torch::randn_like(p) * 0.05);
  }
  auto x = torch::randn({2, 40, 30}), a = torch::randn({2, 40, 12}), p = torch::randn({2, 40, 12});
  auto t = torch::tensor({10, 900}), s = torch::zeros({2, 40}, torch::kLong);
  auto run = [&] {
    d->zero_grad();
    auto y = d(x, t, a, p, s);
    y.square().mean().backward();
    std::vector<torch::Tensor> r{y.detach()};
    for (auto& q : d->parameters())  // the null audio embeddings get none (no stream dropped)
      r.push_back(q.grad().defined() ? q.grad().clone() : torch::zeros_like(q));
    return r;
  };
  auto fast = run(), slow = reference(run);
  EXPECT_GT(fast[0].abs().max().item<float>(), 1e-2);
  for (size_t i = 0; i < fast.size(); ++i) EXPECT_LT(max_rel(fast[i], slow[i]), 1e-4) << i;
}

}  // namespace
}  // namespace sa
