// Generation's options, one typed struct per stage (infer.* in the YAML; the keys stay flat, the
// loader fills each stage's struct once, core/config_schema.cpp): the DDIM sampler, the
// interaction guidance, the root decode, the post-processing, the placement. A stage's function
// takes its own struct, not the whole config. Defaults are the paper's values where the paper
// gives one (its "Settings" and "Interaction Guided Motion Generation": 200 DDIM steps, CFG scale
// 2, control scope 0.8, guidance strengths 0.1 / 20 / 100, imitation cutoff 200), but for the
// sampler's own: infer.guidance (project; the paper's gradient), infer.join_frames and
// infer.clamp_x0 (the paper has neither), which configs/paper.yaml sets to the paper's.
#pragma once

#include <string>

namespace sa {

// infer.*'s modes, read once by the loader (the YAML keeps their names: mode_name, and
// config_schema.cpp's tables, which also reject any other name).
enum class RootDecode { kPosition, kVelocity, kBlend, kDrift };  // position|velocity|blend|drift
enum class GuidanceMode { kProject, kGradient };                 // project|gradient
enum class GuidanceCarry { kAll, kGuided, kOff };                // all|guided|off
enum class HeadAxisMode { kData, kRest };                        // data|rest
enum class StillJoints { kLegs, kAll };                          // legs|all
enum class EnergyMode { kDraw, kFixed, kOff, kData };            // draw|fixed|off|data
const char* mode_name(RootDecode m);
const char* mode_name(GuidanceMode m);
const char* mode_name(GuidanceCarry m);
const char* mode_name(HeadAxisMode m);
const char* mode_name(StillJoints m);
const char* mode_name(EnergyMode m);

// The DDIM sampler and its rounds (infer/sampler.h).
struct DdimOptions {
  int steps = 200;         // infer.ddim_steps
  double eta = 0.0;        // infer.eta
  double clamp_x0 = 6.0;   // the predicted clean motion clamped to +-this (normalised); 0 = off
  bool use_ema = true;     // sample with the checkpoint's EMA weights when it has them
  double cfg_scale = 2.0;  // lambda * cond + (1 - lambda) * uncond
  // CFG only at steps t >= cfg_min_t (of diffusion.steps), the conditional output alone below:
  // guidance in a limited interval (Kynkaenniemi et al. 2024); 0 = every step (the paper).
  int cfg_min_t = 0;
  int hop = 75;  // frames a round advances (2.5 s at 30 fps)
  // At the steps t >= seam_min_t, the new frames' x0 is shifted by the known frames' last frame
  // less the network's estimate of it, the shift faded out over seam_frames new frames (a raised
  // cosine): x_t then continues the known frames at the seam, and the steps below it are the
  // network's own. 0 frames = off. infer.seam_frames, infer.seam_min_t
  int seam_frames = 0;
  int seam_min_t = 0;
};

// The interaction guidance (infer/guidance.h, infer/projection.h, infer/round_constraints.h).
struct GuidanceOptions {
  // How trajectory constraints enter sampling: project (the posture edit that meets them, at the
  // guided steps and the last) or gradient (gradient steps on the loss, the paper's
  // OmniControl-style update). infer.guidance
  GuidanceMode mode = GuidanceMode::kProject;
  // gradient: the accumulated edit added to later x0 predictions: all (every later step),
  // guided (the guided steps only) or off. infer.guidance_carry
  GuidanceCarry carry = GuidanceCarry::kAll;
  double tau = 0.8;       // control scope: guided fraction of the denoising steps
  double smooth_s = 0.1;  // project: the smoothing of the measured head and root
  double ease_s = 0.4;    // gaze and nod targets eased in and out over this long
  // A gaze sets the head's heading alone (toward the partner's head, on the floor): within this
  // many degrees of it the model's own heading is kept (a soft dead band), and the head's pitch,
  // its nods, stays the model's (issue 46: a gaze that set the pitch too erased the listener's
  // nods, 17.9 -> 0.6 a minute on a corpus the director was not written for).
  double gaze_tolerance_deg = 10.0;
  // A nod signal adds a pitch oscillation to the head the model sampled (it does not replace
  // its pitch): nod_deg at the nod's middle, nod_hz, under a raised-cosine envelope.
  double nod_deg = 10.0;
  double nod_hz = 2.0;
  // project: a turn toward a gaze target is split between the upper body and the whole body
  // (the root) as people do it: up to about head_turn_max_deg by the head, the neck and the
  // spine (head_turn_share, neck_turn_share, the spine joints the rest), the remainder by
  // turning the body (a soft split: max * tanh(turn / max) above the root).
  double head_turn_max_deg = 10.0;
  double head_turn_share = 0.55;
  double neck_turn_share = 0.35;
  // The head's facing that gaze and nods steer, in the head's own frame: "data", the body's rest
  // forward seen from the head of the model's mean pose (the checkpoint's feature mean; a rig
  // whose head bone is tilted at rest looks level on it, as its data does); "rest", the body's
  // rest forward itself.
  HeadAxisMode head_axis = HeadAxisMode::kData;
  int updates = 2;  // gradient updates per guided step (infer.guidance_updates)
  double alpha_root_position = 0.1;
  double alpha_root_rotation = 20.0;
  double alpha_head = 100.0;
  int imitation_cutoff = 200;  // similarity replacement while t > this (of diffusion.steps)
};

// The root trajectory from the features' root position and displacement (infer/root_decode.h):
// position (the absolute channel), velocity (integrate the displacement from the window's first
// frame), blend (least squares of both, position weighted by root_blend), drift (the
// displacement integrated, eased once a round onto the absolute channel's end).
struct RootDecodeOptions {
  RootDecode mode = RootDecode::kPosition;  // infer.root_decode
  double blend = 0.05;                      // infer.root_blend
};

// The output filters after sampling (infer/postprocess.h; listed in signals.json and
// rounds.jsonl).
struct PostprocessOptions {
  int join_frames = 15;  // new frames over which a round eases out of the known ones; 0 = off
  // A Gaussian low-pass (sigma in seconds) over the upper body's rotations of each round's new
  // frames, the last step after the join (smooth_frames); 0 = off.
  double output_smooth_s = 0.0;
  // Whether that low-pass takes the head and the neck above it too (true) or leaves them as
  // sampled (false: their nods are the data's).
  bool output_smooth_head = true;
  // A low-pass of the joints that are still (smooth_still): its width (s; 0 off), the speed
  // (degrees/s) at which a joint's weight is half, and which joints: legs (below the root at
  // rest) or all (every joint but the root).
  double still_smooth_s = 0.0;
  double still_speed_deg_s = 10.0;
  StillJoints still_joints = StillJoints::kLegs;
  // Feet on the floor (data/motion/ground.h): after generation, each frame's lowest foot point
  // (End Sites included) kept at or above world y = 0 by lifting the root, the lift eased in and
  // out over ground_ease_s each side. Offline generation (generate, sweeps); not the live stream.
  bool ground = true;
  double ground_ease_s = 0.1;
  // Planted feet held where they landed (data/motion/foot_lock.h): after generation, before the
  // ground step, the root shifted on the floor wherever a foot is planted (slower than
  // foot_lock_speed m/s and within foot_lock_height m of its lowest). Offline generation only.
  bool foot_lock = false;
  double foot_lock_speed = 0.2;
  double foot_lock_height = 0.05;
  double foot_lock_smooth_s = 0.25;  // the root's shift low-passed (s)
};

// Where the two people stand and what they do when no director says (generate).
struct PlacementOptions {
  std::string state = "stand";  // the motion state of rounds without a move (stand | walk | sit)
  bool data_states = true;  // generate --split: condition on each session's own per-frame states
  // generate --split without a director (--no-agent) or without its Scene Designer
  // (agent.scene_designer=false): the two placed as the session's people stood at its first
  // frame, and the model told where the partner is.
  bool data_layout = true;
  double distance = 1.0;   // initial distance (m) and layout when no director places them
  double theta_deg = 0.0;  // B's direction seen from A, relative to A's facing
  double phi_deg = 0.0;    // B's facing relative to facing A
};

// How much each person moves in a round, for a model trained with model.energy_condition
// (model/condition_encoder.h motion_energy; ignored by other models): draw (a quantile of the
// training clips' energies, drawn per person and round), fixed (energy_quantile for every round),
// off (not given: the model's own, as trained with train.energy_dropout) or data (generate
// --split: each person's own energy in the session's motion over the round's window; a figure
// made so is given the real activity and says so).
struct EnergyOptions {
  EnergyMode mode = EnergyMode::kDraw;  // infer.energy
  double quantile = 0.5;                // infer.energy_quantile
  // draw: how much of a person's draw carries into their next round (the correlation of
  // successive rounds' draws on a normal scale): 0 independent rounds. infer.energy_hold
  double hold = 0.0;
};

struct InferConfig {
  std::string checkpoint;  // default: <run.dir>/checkpoints/last.pt
  DdimOptions ddim;
  GuidanceOptions guidance;
  RootDecodeOptions root;
  PostprocessOptions post;
  PlacementOptions placement;
  EnergyOptions energy;
  bool video = true;
};

}  // namespace sa
