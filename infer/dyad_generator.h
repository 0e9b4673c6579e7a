// Round-by-round generation of both people (paper "Dual-person Gesture Generative Model"):
// each round is a K-frame window for both, advancing by infer.hop frames; the overlap is
// inpainted from the previous round, re-expressed in the new window's canonical frame; the
// signals become per-round constraints; the windows' new frames join into world motions.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "core/config.h"
#include "data/motion/features.h"
#include "scene/round_view.h"
#include "scene/signals.h"
#include "train/checkpoint.h"

namespace sa {

struct GeneratedDyad {
  Motion motion[2];       // world placement, the training skeleton, at the store's fps
  nlohmann::json rounds;  // per round: window, signals, constraints, state, agent, timing
  SignalSet signals;      // the given signals and the director's, as applied
  double network_s = 0, other_s = 0;
};

// Per-frame motion states of each person (0 stand, 1 walk, 2 sit; data/motion/motion_state.h) at
// the store's fps, e.g. a test session's own (generate --split); an empty track leaves that person
// to its posture or infer.state. A move signal still makes its round walk.
struct StateTracks {
  std::vector<int> person[2];
};

class DyadGenerator {
 public:
  // `config`: the infer and diffusion settings; meta: the checkpoint's skeleton and statistics.
  DyadGenerator(Denoiser model, const CheckpointMeta& meta, const Config& config);

  // audio_a, audio_b: [frames, A] features at the store's fps (person a's and b's own track).
  // `director`, when given, is asked at the start of every round for more signals (the
  // Dynamic Controller); its record joins the round's entry under "agent".
  GeneratedDyad generate(const FeatureMatrix& audio_a, const FeatureMatrix& audio_b,
                         const SignalSet& signals, uint64_t seed,
                         const RoundDirector& director = {}, const StateTracks& states = {});

  const Skeleton& skeleton() const { return skeleton_; }

 private:
  Denoiser model_;
  CheckpointMeta meta_;
  Config config_;
  Skeleton skeleton_;
  Eigen::Vector3d forward_;
  at::Tensor mean_, std_;
  std::vector<int64_t> upper_rotation_dims_;
  double head_height_ = 1.6;  // rest-pose head height above the root's ground projection
};

// Loads a checkpoint for generation; throws InputError naming it when it is missing.
DyadGenerator load_generator(const std::string& checkpoint, const Config& overrides);

}  // namespace sa
