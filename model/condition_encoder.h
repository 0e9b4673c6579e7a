// The per-frame condition of the denoiser (paper appendix "Model Architecture"): the self
// and partner audio features concatenated along the feature axis (self first) through an
// MLP, plus the diffusion step's embedding and the motion state's learnable embedding.
// A dropped audio stream is replaced by its learned null embedding (classifier-free guidance).
// With audio_norm (model.audio_norm) each audio column is first standardised with buffers that
// training sets from its clips (set_audio_normalisation) and the checkpoint keeps.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <array>

namespace sa {

class ConditionEncoderImpl : public torch::nn::Module {
 public:
  // partner_position: the partner's place is an input (model.partner_condition); motion_dim > 0:
  // the clip's motion energy over motion of that many channels is (model.energy_condition).
  ConditionEncoderImpl(int audio_dim, int hidden, int num_states = 3, bool partner_position = false,
                       bool audio_norm = false, int motion_dim = 0);
  // audio_self, audio_partner: [B, K, A]; t: [B] int64 steps; state: [B, K] int64 (0 stand,
  // 1 walk, 2 sit); drop_self, drop_partner: [B] bool (undefined: keep); partner: [B, 3]
  // partner_position_features, a row of NaN where the place is unknown (undefined: unknown for
  // all; ignored without partner_position); energy: [B] the clip's motion energy
  // (motion_energy), NaN where it is not given (undefined: not given for all; ignored without
  // energy) -> [B, K, H]
  torch::Tensor forward(const torch::Tensor& audio_self, const torch::Tensor& audio_partner,
                        const torch::Tensor& t, const torch::Tensor& state,
                        const torch::Tensor& drop_self = {}, const torch::Tensor& drop_partner = {},
                        const torch::Tensor& partner = {}, const torch::Tensor& energy = {});
  // With audio_norm: the per-column mean and std [A] the audio is standardised with (a std
  // under 1e-6, a column constant in training, is taken as 1). Throws without audio_norm.
  void set_audio_normalisation(const torch::Tensor& mean, const torch::Tensor& std);

  // With energy: which motion channels the energy reads and how ([D] weights, 0 not read;
  // training sets the arms' rotations, each by its std: radians) and the training clips'
  // energies [N], whose mean and std standardise the input and whose 101 percentiles energy_at
  // reads. Both kept in the checkpoint. Throws without energy.
  void set_energy_channels(const torch::Tensor& weights);
  void set_energy_distribution(const torch::Tensor& energies);
  bool has_energy() const { return !energy_in_.is_empty(); }
  // [B, K, D] normalised motion -> [B] its energy (motion_energy over the set channels).
  torch::Tensor energy_of(const torch::Tensor& motion) const;
  // The channel weights set_energy_channels set [D].
  const torch::Tensor& energy_channels() const { return energy_channels_; }
  // The training clips' energy at quantile q in [0, 1] (linear between percentiles).
  double energy_at(double q) const;

 private:
  int hidden_;
  torch::Tensor null_self_, null_partner_;
  torch::nn::Linear audio_in_{nullptr}, audio_out_{nullptr}, time_in_{nullptr}, time_out_{nullptr};
  torch::nn::Embedding state_{nullptr};
  torch::nn::Linear partner_in_{nullptr}, partner_out_{nullptr};
  torch::Tensor null_place_;
  torch::Tensor audio_mean_, audio_std_;  // [A], with audio_norm
  torch::nn::Linear energy_in_{nullptr}, energy_out_{nullptr};
  torch::Tensor null_energy_;
  // With energy: the channels read [D], the training energies' mean and std [1] and their
  // percentiles [101].
  torch::Tensor energy_channels_, energy_mean_, energy_std_, energy_percentiles_;
};
TORCH_MODULE(ConditionEncoder);

// The partner's place as the model sees it: (x, z), the partner's root on the floor in the
// person's canonical frame (metres, facing +X), as its direction and distance
// (x / d, z / d, d); (0, 0, 0) at d = 0.
std::array<float, 3> partner_position_features(double x, double z);

// A clip's motion energy (model.energy_condition): the log of the mean absolute frame-to-frame
// change, each times its weight, of normalised motion [B, K, D] over the channels of non-zero
// weight [D] -> [B]. With the channels' std as weights, the mean change in the data's own units.
// How much a person moves in the window, which the audio leaves open (a listener who shifts and
// one who keeps still): given in training, drawn or set at generation (infer.energy).
torch::Tensor motion_energy(const torch::Tensor& motion, const torch::Tensor& weights);

// Sinusoidal embedding of diffusion steps (Vaswani et al. 2017): t [B] -> [B, dim].
torch::Tensor timestep_embedding(const torch::Tensor& t, int dim, double max_period = 10000.0);

}  // namespace sa
