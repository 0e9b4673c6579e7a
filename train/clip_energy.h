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

// The arms: each hand (data/motion/joint_sets.h) and its parents up to the first joint with
// other children (the chest): shoulder, upper arm, forearm, hand (and a hand's fingers' parent
// chain is the hand itself), ascending.
std::vector<int> arm_joints(const Skeleton& skeleton,
                            const std::map<std::string, std::string>& mirror_pairs = {});

// [D] weights: on the rotation channels of the arms (arm_joints) the channel's std [D] that
// normalised it, so that the energy is the arms' mean change in radians: how often and how far
// the strokes go, not the breathing of a channel whose std is small (the whole upper body's,
// spine and head included, hardly told a session whose listener mirrors the strokes from one
// that does not: docs/generation.md "How much a person moves"); 0 elsewhere.
at::Tensor energy_channel_weights(const Skeleton& skeleton, const at::Tensor& std,
                                  const std::map<std::string, std::string>& mirror_pairs = {});

// The motion energy of the clips `idx` [N] (normalised motion, as training sees it).
at::Tensor clip_energies(const ClipDataset& data, const std::vector<int64_t>& idx,
                         const at::Tensor& weights);

}  // namespace sa
