#include "data/audio/wavlm/attention.h"

#include <torch/torch.h>

#include <cmath>

#include "data/audio/wavlm/relative_position_bias.h"

namespace sa {

WavLMAttentionImpl::WavLMAttentionImpl(const WavLMConfig& c, bool owns_bias) : config_(c) {
  const int H = c.hidden_size;
  q_proj_ = register_module("q_proj", torch::nn::Linear(H, H));
  k_proj_ = register_module("k_proj", torch::nn::Linear(H, H));
  v_proj_ = register_module("v_proj", torch::nn::Linear(H, H));
  out_proj_ = register_module("out_proj", torch::nn::Linear(H, H));
  if (c.relative_position_bias()) {
    const int head_dim = H / c.num_attention_heads;
    gru_rel_pos_linear_ = register_module("gru_rel_pos_linear", torch::nn::Linear(head_dim, 8));
    gru_rel_pos_const_ =
        register_parameter("gru_rel_pos_const", torch::ones({1, c.num_attention_heads, 1, 1}));
    if (owns_bias) {
      rel_attn_embed_ = register_module("rel_attn_embed",
                                        torch::nn::Embedding(c.num_buckets, c.num_attention_heads));
    }
  }
}

torch::Tensor WavLMAttentionImpl::forward(const torch::Tensor& x, torch::Tensor& position_bias) {
  const int64_t B = x.size(0), T = x.size(1), heads = config_.num_attention_heads;
  const int64_t head_dim = config_.hidden_size / heads;
  auto split = [&](const torch::Tensor& t) {
    return t.view({B, T, heads, head_dim}).transpose(1, 2);
  };
  auto q = split(q_proj_(x)) * (1.0 / std::sqrt(double(head_dim)));
  auto k = split(k_proj_(x)), v = split(v_proj_(x));
  auto logits = torch::matmul(q, k.transpose(-1, -2));  // [B, heads, T, T]
  if (config_.relative_position_bias()) {
    if (!position_bias.defined() && rel_attn_embed_) {
      auto buckets =
          relative_position_buckets(T, T, config_.num_buckets, config_.max_bucket_distance);
      position_bias = rel_attn_embed_(buckets.to(x.device())).permute({2, 0, 1});  // [heads, T, T]
    }
    if (position_bias.defined()) {
      auto gate = relative_position_gate(gru_rel_pos_linear_(split(x)), gru_rel_pos_const_);
      logits = logits + gate * position_bias.unsqueeze(0);
    }
  }
  auto out = torch::matmul(torch::softmax(logits, -1), v);  // [B, heads, T, head_dim]
  return out_proj_(out.transpose(1, 2).reshape({B, T, config_.hidden_size}));
}

}  // namespace sa
