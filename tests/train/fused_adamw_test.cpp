#include "train/fused_adamw.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>

namespace sa {
namespace {

// Three parameters, five steps of fixed gradients, weight decay on.
std::vector<torch::Tensor> params() {
  torch::manual_seed(3);
  return {torch::randn({1000}, torch::requires_grad()),
          torch::randn({7, 5}, torch::requires_grad()),
          torch::randn({70001}, torch::requires_grad())};
}

template <typename Optimizer>
std::vector<torch::Tensor> train(std::vector<torch::Tensor> p, int steps, Optimizer& opt) {
  for (int s = 0; s < steps; ++s) {
    for (size_t i = 0; i < p.size(); ++i)
      p[i].mutable_grad() = torch::sin(p[i].detach() * (s + 1) + static_cast<double>(i));
    opt.step();
  }
  return p;
}

const auto kOptions = torch::optim::AdamWOptions(1e-2).weight_decay(0.05);

TEST(FusedAdamW, SameUpdatesAsLibTorchAdamW) {
  auto a = params(), b = params();
  torch::optim::AdamW reference(a, kOptions);
  FusedAdamW fused(b, kOptions);
  train(a, 5, reference);
  train(b, 5, fused);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_GT((a[i] - params()[i]).abs().max().item<float>(), 1e-2);  // it moved
    EXPECT_LT((a[i] - b[i]).abs().max().item<float>(), 1e-6) << i;
  }
}

TEST(FusedAdamW, ItsSavedStateResumesInLibTorchAdamW) {
  auto a = params(), b = params();
  FusedAdamW fused(a, kOptions);
  train(a, 3, fused);
  torch::serialize::OutputArchive out;
  fused.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);
  // b continues from a's parameters and state in LibTorch's own AdamW; a continues fused.
  for (size_t i = 0; i < a.size(); ++i) b[i].detach().copy_(a[i].detach());
  torch::optim::AdamW reference(b, kOptions);
  torch::serialize::InputArchive in;
  std::istringstream read(bytes.str());
  in.load_from(read);
  reference.load(in);
  train(a, 2, fused);
  train(b, 2, reference);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).abs().max().item<float>(), 1e-6);
}

}  // namespace
}  // namespace sa
