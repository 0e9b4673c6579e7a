#include "data/audio/wavlm/positional_embedding.h"

#include <torch/torch.h>

namespace sa {

PositionalConvEmbeddingImpl::PositionalConvEmbeddingImpl(const WavLMConfig& c)
    : even_kernel_(c.num_conv_pos_embeddings % 2 == 0) {
  conv_ = register_module(
      "conv", torch::nn::Conv1d(
                  torch::nn::Conv1dOptions(c.hidden_size, c.hidden_size, c.num_conv_pos_embeddings)
                      .padding(c.num_conv_pos_embeddings / 2)
                      .groups(c.num_conv_pos_embedding_groups)));
}

torch::Tensor PositionalConvEmbeddingImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = conv_(x.transpose(1, 2));
  if (even_kernel_) y = y.narrow(2, 0, y.size(2) - 1);
  return torch::gelu(y).transpose(1, 2);
}

torch::Tensor weight_norm_dim2(const torch::Tensor& g, const torch::Tensor& v) {
  return g * v / v.pow(2).sum(at::IntArrayRef{0, 1}, true).sqrt();
}

}  // namespace sa
