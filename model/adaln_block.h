// A transformer block modulated by AdaLN-Zero (Peebles & Xie 2023, "DiT"): the condition
// gives a shift, scale and gate for the self-attention and for the feed-forward branch; the
// modulation layer starts at zero, so an untrained block is the identity.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

namespace sa {

struct AdaLNBlockOptions {
  int hidden = 1280;
  int heads = 8;
  int ff_mult = 4;
  double dropout = 0.0;
};

class AdaLNZeroBlockImpl : public torch::nn::Module {
 public:
  explicit AdaLNZeroBlockImpl(const AdaLNBlockOptions& o);
  // x: [B, K, H] features; c: [B, K, H] the per-frame condition (after SiLU) -> [B, K, H]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& c);

 private:
  AdaLNBlockOptions o_;
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr};
  torch::nn::Linear qkv_{nullptr}, out_{nullptr}, fc1_{nullptr}, fc2_{nullptr},
      modulation_{nullptr};
};
TORCH_MODULE(AdaLNZeroBlock);

// x * (1 + scale) + shift, all [B, K, H].
torch::Tensor modulate(const torch::Tensor& x, const torch::Tensor& shift,
                       const torch::Tensor& scale);

}  // namespace sa
