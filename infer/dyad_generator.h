// Round-by-round generation of both people (paper "Dual-person Gesture Generative Model"):
// each round is a K-frame window for both, advancing by infer.hop frames; the overlap is
// inpainted from the previous round, re-expressed in the new window's canonical frame; the
// signals become per-round constraints (infer/round_constraints.h); the windows' new frames
// join into world motions.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <random>
#include <string>

#include "core/config.h"
#include "data/motion/features.h"
#include "infer/guidance.h"
#include "infer/postprocess.h"
#include "infer/round_constraints.h"
#include "model/checkpoint.h"
#include "model/prediction.h"
#include "scene/round_view.h"
#include "scene/signals.h"

namespace sa {

struct AudioFeatureOptions;

struct GeneratedDyad {
  Motion motion[2];  // world placement, the training skeleton, at the store's fps
  // The network's own frames of each round, decoded but not filtered (no join, low-pass or
  // ground step; infer/postprocess.h): generate's raw/ output. Empty unless DyadRun::keep_raw.
  Motion raw[2];
  nlohmann::json rounds;  // per round: window, signals, constraints, state, agent, timing
  SignalSet signals;      // the given signals and the director's, as applied
  // The conversation frame of motion[p]'s first frame: 0, unless a stream has handed the
  // earlier frames off (drop_sent_frames) to keep its memory flat.
  int64_t first_frame = 0;
  double network_s = 0, other_s = 0;
  // What was done to the network's output, in order, with its parameters (signals.json's
  // "postprocess"): the root decode, the round join, the low-passes, the ground step and what
  // it lifted per person.
  nlohmann::json postprocess = nlohmann::json::array();
};

// Per-frame motion states of each person (0 stand, 1 walk, 2 sit; data/motion/motion_state.h) at
// the store's fps, e.g. a test session's own (generate --split); an empty track leaves that person
// to its posture or infer.state. A move signal still makes its round walk.
struct StateTracks {
  std::vector<int> person[2];
  // Each person's own motion as features [frames, D] at the store's fps (infer.energy: data),
  // else empty.
  FeatureMatrix motion[2];
};

// What a conversation keeps between its rounds (DyadGenerator::begin, run_round).
struct DyadRun {
  SignalSet signals;  // the given ones and the director's so far
  GeneratedDyad out;
  Placement initial[2];
  std::optional<Guidance> guidance;
  at::Generator gen;
  Eigen::RowVectorXf silence;  // the audio that pads past the end
  bool keep_raw = false;       // out.raw too (generate: yes; a stream: no)
  int round = 0;
  int ddim_steps = 0;  // the rounds' DDIM steps (0: infer.ddim_steps); a stream's, as it falls back
  // infer.energy: draw: each person's last draw on a normal scale (infer.energy_hold carries it
  // on), from its own generator so that the sampling noise stays as without the condition.
  std::mt19937_64 energy_rng;
  double energy_normal[2] = {0, 0};
};

// One round: the window [start, start + K) with its frames before start + first_new known
// (the inpainted prefix), the new frames kept up to conversation frame `keep_until`.
struct RoundSpan {
  int start = 0, first_new = 0;
  int64_t keep_until = 0;
  int64_t audio_first = 0;  // the conversation frame of the audio features' first row
};

// Drops each person's frames before conversation frame `keep_from` (those a stream has already
// written out); the rounds go on from the frames kept, which must include the next window's.
void drop_sent_frames(GeneratedDyad& out, int64_t keep_from);

// The one config a generator runs with, merged where the checkpoint meets the command line:
// what the model was trained with from the checkpoint's config (model, diffusion, the audio
// features' settings), everything else from the user's (infer, stream, agent, data, eval,
// runtime), and the audio's paths (audio.wavlm_dir, audio.cache_dir) the user's where given: a
// checkpoint trained on another machine names that machine's WavLM folder.
Config generation_config(const Config& trained, const Config& user);

class DyadGenerator {
 public:
  // `trained`: the checkpoint; `config`: the one resolved config it samples with
  // (generation_config of the checkpoint's and the user's).
  DyadGenerator(TrainedModel trained, const Config& config);

  // audio_a, audio_b: [frames, A] features at the store's fps (person a's and b's own track).
  // `director`, when given, is asked at the start of every round for more signals (the
  // Dynamic Controller); its record joins the round's entry under "agent".
  GeneratedDyad generate(const FeatureMatrix& audio_a, const FeatureMatrix& audio_b,
                         const SignalSet& signals, uint64_t seed,
                         const RoundDirector& director = {}, const StateTracks& states = {});

  // The same as named steps, for callers that feed the audio as it comes (socialagent stream):
  // the run before its first round (`audio_a` gives the silence that pads windows past the
  // audio), then one round at a time; the audio rows are those known so far.
  DyadRun begin(const SignalSet& signals, uint64_t seed, const FeatureMatrix& audio_a) const;
  // Returns whether the round was guided; appends the round's record to run.out.rounds.
  bool run_round(DyadRun& run, const RoundSpan& span, const FeatureMatrix& audio_a,
                 const FeatureMatrix& audio_b, const RoundDirector& director = {},
                 const StateTracks& states = {});

  const Skeleton& skeleton() const { return skeleton_; }
  // The body's facing in the root's rest frame (data/motion/motion_ops.h skeleton_forward).
  const Eigen::Vector3d& forward() const { return forward_; }
  const CheckpointMeta& meta() const { return meta_; }
  // The resolved config it samples with, and its infer settings.
  const Config& config() const { return config_; }
  const InferConfig& infer() const { return config_.infer; }
  // The head's facing that gaze and nods steer, unit length, in the head's frame (infer.head_axis,
  // data/motion/head_axis.h neutral_head_axis); log_head_axis logs it against the rest forward.
  Eigen::Vector3d head_axis() const;
  void log_head_axis() const;

 private:
  Guidance make_guidance() const;  // the guidance of infer.*, on this model's skeleton
  RoundGeometry round_geometry(int round, const RoundSpan& span, const Placement initial[2],
                               const GeneratedDyad& out, int head_joint) const;
  RoundView director_view(const RoundGeometry& g, int64_t frames, const Placement initial[2],
                          const GeneratedDyad& out, int head_joint) const;
  // The known first frames of each person in the round's canonical frame, normalised.
  at::Tensor known_prefix(const RoundGeometry& g, const GeneratedDyad& out) const;
  // Where each one's partner stands at the window's first frame, in the person's own frame
  // [2, 3] (NaN rows: unknown to the model, without a layout).
  at::Tensor partner_places(const RoundGeometry& g, const Placement initial[2],
                            const GeneratedDyad& out, bool has_layout) const;
  // infer.foot_lock: each person's planted feet held (data/motion/foot_lock.h), reported in
  // the postprocess step before the ground step.
  void lock_feet(GeneratedDyad& out, const std::vector<int>& feet) const;
  // Decodes the round's x0 [2, K, D] and appends its new frames (up to `frames` in all) to the
  // world motions `motion`, whose first frame is conversation frame `first_frame`.
  void append_new_frames(const at::Tensor& x0, const RoundGeometry& g, int64_t frames,
                         int64_t first_frame, Motion (&motion)[2]) const;

  Denoiser model_;
  Diffusion diffusion_;
  CheckpointMeta meta_;
  Config config_;
  Skeleton skeleton_;
  Eigen::Vector3d forward_;
  at::Tensor mean_, std_;
  FilterColumns filter_;      // the window filters' columns (infer/postprocess.h)
  double head_height_ = 1.6;  // rest-pose head height above the root's ground projection
};

// Throws InputError naming `checkpoint` unless the audio features this build computes for the
// checkpoint's settings `ao` are the ones it was trained on: `width` of them, named `trained`
// (audio_feature_settings; empty in a checkpoint that predates the name: the width alone).
void check_trained_audio(const std::string& checkpoint, int width, const std::string& trained,
                         const AudioFeatureOptions& ao);

// Loads a checkpoint for generation (the EMA weights when infer.use_ema and it has them);
// throws InputError naming it when it is missing or unreadable.
DyadGenerator load_generator(const std::string& checkpoint, const Config& overrides);

}  // namespace sa
