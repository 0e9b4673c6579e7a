// The dual-person denoiser (paper section "Dual-person Gesture Generative Model" and appendix
// "Model Architecture"): a temporal CNN on the noisy motion, N AdaLN-Zero transformer blocks
// conditioned per frame on both speakers' audio, the diffusion step and the motion state (and,
// with model.partner_condition, where the partner stands), and a zero-initialised output layer
// predicting eps, x0 or v (diffusion.prediction; per frame, or over model.output_kernel frames).
// With model.self_condition the CNN also reads the network's own estimate of the clean motion;
// with model.prefix_condition, a flag per frame: the frames the caller gave clean; with
// model.partner_motion, the partner's noisy motion at the same step and a flag that it is given.
// With model.x_skip the output adds x_t times a per-channel gain set by the condition.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

#include "core/config.h"
#include "model/condition_encoder.h"

namespace sa {

struct DenoiserOptions {
  int motion_dim = 0;  // D = 3J + 6 (data/motion/features.h)
  int audio_dim = 0;   // A per speaker
  ModelConfig model;   // sizes; defaults are the paper's
};

class DenoiserImpl : public torch::nn::Module {
 public:
  explicit DenoiserImpl(const DenoiserOptions& o);
  // x_t: [B, K, D] normalised noisy motion; t: [B] int64; audio_*: [B, K, A]; state: [B, K]
  // int64; drop_*: [B] bool (undefined: keep the audio); partner: [B, 3] the partner's place
  // (model/condition_encoder.h; NaN rows or undefined: unknown); energy: [B] the clip's motion
  // energy (model.energy_condition; NaN or undefined: not given); x0_self: [B, K, D] the
  // network's own estimate of the clean motion (model.self_condition; undefined: zeros, as
  // at the first step); known: [B] int64, how many of the window's first frames x_t holds clean
  // (model.prefix_condition; undefined: none); partner_x: [B, K, D] the partner's x_t at the same
  // step (model.partner_motion; undefined or a row with a NaN: not given) -> the prediction
  // [B, K, D]
  torch::Tensor forward(const torch::Tensor& x_t, const torch::Tensor& t,
                        const torch::Tensor& audio_self, const torch::Tensor& audio_partner,
                        const torch::Tensor& state, const torch::Tensor& drop_self = {},
                        const torch::Tensor& drop_partner = {}, const torch::Tensor& partner = {},
                        const torch::Tensor& energy = {}, const torch::Tensor& x0_self = {},
                        const torch::Tensor& known = {}, const torch::Tensor& partner_x = {});
  // Whether forward reads x0_self (model.self_condition).
  bool self_conditioned() const { return o_.model.self_condition; }
  // Whether forward reads the known frames clean, flagged by `known` (model.prefix_condition).
  bool prefix_conditioned() const { return o_.model.prefix_condition; }
  // Whether forward reads the partner's noisy motion (model.partner_motion).
  bool partner_motion_conditioned() const { return o_.model.partner_motion; }
  const DenoiserOptions& options() const { return o_; }
  // With model.audio_norm: the audio columns' mean and std [A] (ConditionEncoder).
  void set_audio_normalisation(const torch::Tensor& mean, const torch::Tensor& std) {
    condition_->set_audio_normalisation(mean, std);
  }
  // With model.energy_condition: the clip energy's definition and distribution (ConditionEncoder).
  ConditionEncoder& condition() { return condition_; }
  const ConditionEncoder& condition() const { return condition_; }

 private:
  DenoiserOptions o_;
  torch::nn::Linear conv1_{nullptr}, conv2_{nullptr};
  torch::Tensor position_;
  ConditionEncoder condition_{nullptr};
  torch::nn::ModuleList blocks_{nullptr};
  torch::nn::LayerNorm final_norm_{nullptr};
  torch::nn::Linear final_modulation_{nullptr}, final_out_{nullptr};
  torch::nn::Linear x_skip_{nullptr};  // model.x_skip: the gain on x_t per output channel
};
TORCH_MODULE(Denoiser);

// A 1-D convolution over time as unfold + matmul: x [B, K, C] -> windows [B, K, C * kernel]
// (centred; padded with zeros, or with copies of the first and last frame), fed to a
// Linear(C * kernel, out). The same operator as Conv1d, through the BLAS matmul (LibTorch
// 1.13's CPU conv1d backward returned inf gradients here).
torch::Tensor temporal_windows(const torch::Tensor& x, int kernel, bool replicate = false);

// [B, K, 1]: 1 at each row's first known[b] frames, 0 after (known: [B] int64).
torch::Tensor known_mask(const torch::Tensor& known, int64_t K);

// The front end's input channels per frame: x_t and what model.self_condition,
// prefix_condition and partner_motion add beside it.
int front_end_channels(const DenoiserOptions& o);

// Floating-point operations of one forward pass over a [batch, frames] window (multiply-adds
// counted as 2; the matmuls only), for throughput reports.
double denoiser_forward_flops(const DenoiserOptions& o, int64_t batch, int64_t frames);

// The number of trainable parameters.
int64_t parameter_count(torch::nn::Module& module);

}  // namespace sa
