// What a model trained with model.energy_condition reads of each clip's motion, and the training
// clips' energies it draws from at generation (model/condition_encoder.h motion_energy).
#pragma once

#include <ATen/core/Tensor.h>

#include <map>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

class ClipDataset;

// [D] weights: on the rotation channels of the upper body's joints (data/motion/joint_sets.h
// `upper`: spine, neck, head, arms, hands) the channel's std [D] that normalised it, so that
// the energy is the mean change in radians and the arms' strokes count as they move, not the
// breathing of a channel whose std is small; 0 elsewhere (the legs, the root's channels).
at::Tensor energy_channel_weights(const Skeleton& skeleton, const at::Tensor& std,
                                  const std::map<std::string, std::string>& mirror_pairs = {});

// The motion energy of the clips `idx` [N] (normalised motion, as training sees it).
at::Tensor clip_energies(const ClipDataset& data, const std::vector<int64_t>& idx,
                         const at::Tensor& weights);

}  // namespace sa
