// AdamW (torch::optim::AdamW's update, options and saved state, so checkpoints load either way)
// with each parameter's update in one pass over its memory instead of eight tensor operations:
// at the paper's size (191M parameters) the optimizer step was 0.35 s of a 2.3 s training step,
// all of it memory traffic. Contiguous float CPU parameters without amsgrad take the fused
// loop; anything else takes torch::optim::AdamW::step. tests/train/fused_adamw_test.cpp checks
// both against each other.
#pragma once

#include <torch/optim/adamw.h>

#include <vector>

namespace sa {

class FusedAdamW : public torch::optim::AdamW {
 public:
  FusedAdamW(std::vector<torch::Tensor> params, torch::optim::AdamWOptions options)
      : torch::optim::AdamW(std::move(params), std::move(options)) {}
  torch::Tensor step(LossClosure closure = nullptr) override;
};

}  // namespace sa
