#include "model/denoiser.h"

#include <torch/torch.h>

#include "model/cpu_kernels.h"

#include "model/adaln_block.h"

namespace sa {

DenoiserImpl::DenoiserImpl(const DenoiserOptions& o) : o_(o) {
  const ModelConfig& m = o.model;
  TORCH_CHECK(o.motion_dim > 0 && o.audio_dim > 0,
              "Denoiser: motion_dim and audio_dim must be > 0");
  auto conv = [&](int in) { return torch::nn::Linear(in * m.cnn_kernel, m.hidden); };
  // With self-conditioning the front end reads x_t and the estimate side by side; with the
  // prefix condition, the known frames' flag beside them; with the partner's motion, that and
  // its flag.
  conv1_ = register_module("cnn1", conv(front_end_channels(o)));
  conv2_ = register_module("cnn2", conv(m.hidden));
  position_ = register_parameter("position", torch::randn({m.max_frames, m.hidden}) * 0.02);
  condition_ = register_module(
      "condition", ConditionEncoder(o.audio_dim, m.hidden, 3, m.partner_condition, m.audio_norm,
                                    m.energy_condition ? o.motion_dim : 0));
  blocks_ = register_module("blocks", torch::nn::ModuleList());
  for (int i = 0; i < m.blocks; ++i)
    blocks_->push_back(AdaLNZeroBlock(AdaLNBlockOptions{m.hidden, m.heads, m.ff_mult, m.dropout}));
  final_norm_ = register_module(
      "final_norm",
      torch::nn::LayerNorm(
          torch::nn::LayerNormOptions({m.hidden}).elementwise_affine(false).eps(1e-6)));
  final_modulation_ =
      register_module("final_modulation", torch::nn::Linear(m.hidden, 2 * m.hidden));
  final_out_ =
      register_module("final_out", torch::nn::Linear(m.hidden * m.output_kernel, o.motion_dim));
  if (m.x_skip) x_skip_ = register_module("x_skip", torch::nn::Linear(m.hidden, o.motion_dim));
  torch::NoGradGuard no_grad;
  for (auto* l : {&final_modulation_, &final_out_, &x_skip_}) {
    if (!*l) continue;
    (*l)->weight.zero_();
    (*l)->bias.zero_();
  }
}

torch::Tensor DenoiserImpl::forward(const torch::Tensor& x_t, const torch::Tensor& t,
                                    const torch::Tensor& audio_self,
                                    const torch::Tensor& audio_partner, const torch::Tensor& state,
                                    const torch::Tensor& drop_self,
                                    const torch::Tensor& drop_partner, const torch::Tensor& partner,
                                    const torch::Tensor& energy, const torch::Tensor& x0_self,
                                    const torch::Tensor& known, const torch::Tensor& partner_x) {
  const int64_t K = x_t.size(1);
  TORCH_CHECK(x_t.dim() == 3 && x_t.size(2) == o_.motion_dim, "Denoiser: x_t must be [B, K, ",
              o_.motion_dim, "], got ", x_t.sizes());
  TORCH_CHECK(K <= o_.model.max_frames, "Denoiser: ", K, " frames exceed model.max_frames ",
              o_.model.max_frames);
  TORCH_CHECK(audio_self.size(-1) == o_.audio_dim, "Denoiser: audio must have ", o_.audio_dim,
              " features, got ", audio_self.sizes());
  const int k = o_.model.cnn_kernel;
  torch::Tensor input = x_t;
  if (o_.model.self_condition) {
    TORCH_CHECK(!x0_self.defined() || x0_self.sizes() == x_t.sizes(),
                "Denoiser: x0_self must be shaped as x_t ", x_t.sizes(), ", got ", x0_self.sizes());
    input = torch::cat({x_t, x0_self.defined() ? x0_self : torch::zeros_like(x_t)}, -1);
  }
  if (o_.model.prefix_condition) {
    TORCH_CHECK(!known.defined() || known.numel() == x_t.size(0),
                "Denoiser: known must hold one length per sample, got ", known.sizes());
    input =
        torch::cat({input, known.defined() ? known_mask(known, K).to(input.dtype())
                                           : torch::zeros({x_t.size(0), K, 1}, input.options())},
                   -1);
  }
  if (o_.model.partner_motion) {
    TORCH_CHECK(!partner_x.defined() || partner_x.sizes() == x_t.sizes(),
                "Denoiser: partner_x must be shaped as x_t ", x_t.sizes(), ", got ",
                partner_x.sizes());
    // Not given: zeros and the flag off. A NaN row (a batch's person without a partner) is not
    // given either.
    at::Tensor given = torch::zeros({x_t.size(0), 1, 1}, input.options()), motion;
    if (partner_x.defined()) {
      given = torch::isfinite(partner_x).all(2, true).all(1, true).to(input.dtype());
      motion = torch::nan_to_num(partner_x, 0.0, 0.0, 0.0) * given;
    } else {
      motion = torch::zeros_like(x_t);
    }
    input = torch::cat({input, motion, given.expand({-1, K, 1})}, -1);
  }
  auto h = torch::gelu(dense(
      conv2_,
      temporal_windows(torch::gelu(dense(conv1_, temporal_windows(input, k))), k)));  // [B, K, H]
  h = h + position_.narrow(0, 0, K).unsqueeze(0);
  auto c = torch::silu(
      condition_(audio_self, audio_partner, t, state, drop_self, drop_partner, partner, energy));
  for (const auto& block : *blocks_) h = block->as<AdaLNZeroBlock>()->forward(h, c);
  auto mod = dense(final_modulation_, c).chunk(2, -1);
  h = modulate(final_norm_(h), mod[0], mod[1]);
  // The output layer's windows repeat the edge frames: zeros there would pull the window's last
  // frames (the newest of a round) toward the layer's bias, a jerk at every round's end.
  if (o_.model.output_kernel > 1) h = temporal_windows(h, o_.model.output_kernel, true);
  auto out = dense(final_out_, h);
  if (x_skip_) out = out + dense(x_skip_, c) * x_t;
  return out;
}

torch::Tensor temporal_windows(const torch::Tensor& x, int kernel, bool replicate) {
  const int left = kernel / 2, right = kernel - 1 - left;
  const int64_t K = x.size(1);
  auto padded = replicate ? torch::cat({x.narrow(1, 0, 1).expand({-1, left, -1}), x,
                                        x.narrow(1, K - 1, 1).expand({-1, right, -1})},
                                       1)
                          : torch::constant_pad_nd(x, {0, 0, left, right});  // [B, K + k - 1, C]
  auto windows = padded.unfold(1, kernel, 1);                                // [B, K, C, k]
  return windows.transpose(2, 3).reshape(
      {x.size(0), x.size(1), x.size(2) * kernel});  // [B, K, k * C]
}

torch::Tensor known_mask(const torch::Tensor& known, int64_t K) {
  auto frames = torch::arange(K, known.options().dtype(torch::kLong)).view({1, K});
  return (frames < known.view({-1, 1}).to(torch::kLong)).unsqueeze(-1).to(torch::kFloat32);
}

int front_end_channels(const DenoiserOptions& o) {
  const ModelConfig& m = o.model;
  return o.motion_dim * (m.self_condition ? 2 : 1) + (m.prefix_condition ? 1 : 0) +
         (m.partner_motion ? o.motion_dim + 1 : 0);
}

double denoiser_forward_flops(const DenoiserOptions& o, int64_t batch, int64_t frames) {
  const double H = o.model.hidden, K = frames, k = o.model.cnn_kernel, D = o.motion_dim,
               A = o.audio_dim;
  const double D_in = front_end_channels(o);
  double per_frame = D_in * k * H + H * k * H                     // temporal CNN
                     + 2 * A * H + H * H                          // audio MLP
                     + H * 2 * H + H * o.model.output_kernel * D  // final modulation, output
                     + (o.model.x_skip ? H * D : 0.0);            // the skip's gain
  double block = 6 * H * H + 3 * H * H + H * H + 2 * o.model.ff_mult * H * H;  // per frame
  double attention = 2 * K * H;  // QK^T and AV, per frame
  return 2.0 * batch * K * (per_frame + o.model.blocks * (block + attention));
}

int64_t parameter_count(torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace sa
