#include "model/adaln_block.h"

#include <torch/torch.h>

#include "model/cpu_kernels.h"

#include <cmath>

namespace sa {

torch::Tensor modulate(const torch::Tensor& x, const torch::Tensor& shift,
                       const torch::Tensor& scale) {
  return torch::addcmul(shift, x, 1 + scale);
}

AdaLNZeroBlockImpl::AdaLNZeroBlockImpl(const AdaLNBlockOptions& o) : o_(o) {
  TORCH_CHECK(o.hidden % o.heads == 0, "AdaLNZeroBlock: hidden ", o.hidden,
              " is not a multiple of heads ", o.heads);
  auto ln = [&] {
    return torch::nn::LayerNorm(
        torch::nn::LayerNormOptions({o.hidden}).elementwise_affine(false).eps(1e-6));
  };
  norm1_ = register_module("norm1", ln());
  norm2_ = register_module("norm2", ln());
  qkv_ = register_module("qkv", torch::nn::Linear(o.hidden, 3 * o.hidden));
  out_ = register_module("attn_out", torch::nn::Linear(o.hidden, o.hidden));
  fc1_ = register_module("ff_in", torch::nn::Linear(o.hidden, o.ff_mult * o.hidden));
  fc2_ = register_module("ff_out", torch::nn::Linear(o.ff_mult * o.hidden, o.hidden));
  modulation_ = register_module("modulation", torch::nn::Linear(o.hidden, 6 * o.hidden));
  torch::NoGradGuard no_grad;
  modulation_->weight.zero_();
  modulation_->bias.zero_();
}

torch::Tensor AdaLNZeroBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& c) {
  auto mod =
      dense(modulation_, c).chunk(6, -1);  // shift, scale, gate for attention, then feed-forward
  const int64_t B = x.size(0), K = x.size(1), head_dim = o_.hidden / o_.heads;
  auto h = modulate(norm1_(x), mod[0], mod[1]);
  auto qkv = dense(qkv_, h)
                 .view({B, K, 3, o_.heads, head_dim})
                 .permute({2, 0, 3, 1, 4});  // [3, B, heads, K, hd]
  // q / sqrt(d) before the product: the same scores as dividing them, on K/d times fewer values
  // (forward and backward).
  auto att = torch::softmax(
      batched_matmul(qkv[0] * (1.0 / std::sqrt(double(head_dim))), qkv[1].transpose(-1, -2)), -1);
  att = torch::dropout(att, o_.dropout, is_training());
  auto a = dense(out_, batched_matmul(att, qkv[2]).transpose(1, 2).reshape({B, K, o_.hidden}));
  auto y = torch::addcmul(x, mod[2], a);  // x + gate * a, one pass
  auto f = dense(
      fc2_, torch::dropout(torch::gelu(dense(fc1_, modulate(norm2_(y), mod[3], mod[4])), "tanh"),
                           o_.dropout, is_training()));
  return torch::addcmul(y, mod[5], f);
}

}  // namespace sa
