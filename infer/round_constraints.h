// What the director's signals ask of one round: a pure translation of the signals (absolute
// times, world placement) into each person's constraints in the window's canonical frame
// (gaze and nod head targets eased in and out, a move's root target, imitation frames) and the
// round's motion states, with a record of both for rounds.jsonl. No sampling, no LibTorch.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <vector>

#include "core/infer_options.h"
#include "scene/signals.h"
#include "scene/world.h"

namespace sa {

// The constraints on one person in one round, in the window's canonical frame, frames
// counted from the window's first.
struct RoundConstraints {
  bool root = false;   // a position and facing target (a move signal)
  int root_frame = 0;  // the target holds here; frames from root_from ease toward it
  int root_from = 0;
  // Where the person stands at the last known frame: the start of gradient guidance's path
  // (projection keeps the model's own path and eases in a correction toward the target).
  Eigen::Vector2d root_start = Eigen::Vector2d::Zero();
  double root_start_yaw = 0;
  Eigen::Vector2d root_xz = Eigen::Vector2d::Zero();
  double root_yaw = 0;
  std::vector<int> head_frames;               // gaze and nod: target head directions
  std::vector<Eigen::Vector3d> head_targets;  // unit vectors, canonical frame
  std::vector<double> head_weights;           // per head frame in [0, 1] (easing); empty: 1
  // Per head frame: the elevation a nod adds to the head the model sampled (radians, + up);
  // projection adds it (infer/projection.h), gradient guidance aims at head_targets.
  std::vector<double> nod_pitch;
  // Gaze: on these frames the head turns toward the partner's head as currently predicted;
  // the partner's canonical frame maps into this one by partner_yaw and partner_shift.
  std::vector<int> gaze_frames;
  std::vector<double> gaze_weights;  // per gaze frame in [0, 1] (easing); empty: 1
  // The gaze signal's frames [gaze_from, gaze_to) in this window (gaze_from < 0: it began in
  // an earlier round) and its easing in frames: projection guidance's body turn follows them.
  int gaze_from = 0, gaze_to = 0, gaze_ease = 0;
  bool seated = false;  // the round's state is sit: a body turn turns the torso, not the legs
  double partner_yaw = 0;
  Eigen::Vector3d partner_shift = Eigen::Vector3d::Zero();
  int imitate_from = -1, imitate_to = -1;  // frames copying the partner's upper body

  // A root, head or gaze target (what trajectory guidance acts on).
  bool trajectory() const { return root || !head_frames.empty() || !gaze_frames.empty(); }
  bool any() const { return trajectory() || imitate_from >= 0; }
};

// A nod's added head elevation (radians, + up) at frame f of a nod `frames` long: an
// oscillation at `hz` under a raised-cosine envelope, `degrees` at the middle (a half-sine
// envelope starts and ends with a slope, a jerk the data never has); 0 outside [0, frames).
double nod_pitch(int f, int frames, double fps, double degrees, double hz);

// The weight of frame f of a constraint over frames [f0, f1) eased in over `ease` frames after
// f0 and out over `ease` frames after f1: smoothstep up, 1 inside, smoothstep down; 0 outside
// [f0, f1 + ease). ease <= 0: 1 on [f0, f1), 0 elsewhere.
double constraint_weight(int f, int f0, int f1, int ease);

// Where a round stands: its window in the conversation and each person's canonical frame, head
// and body at the last known frame (the first round: the layout's places, the rest pose).
struct RoundGeometry {
  int round = 0;
  int start = 0;      // the window's first frame in the conversation
  int frames = 0;     // K, the window's length
  int first_new = 0;  // the first frame this round adds (0 in the first round, else K - hop)
  double fps = 30;
  Placement place[2];                    // each person's canonical frame of this window
  Eigen::Vector3d head_world[2];         // each head's world position at the last known frame
  Eigen::Vector2d root_canonical[2];     // each root (x, z) there, in its own canonical frame
  double heading_canonical[2] = {0, 0};  // each body's facing there, in its canonical frame
};

struct RoundDirection {
  std::vector<RoundConstraints> constraints = std::vector<RoundConstraints>(2);
  std::array<int, 2> state = {0, 0};  // 0 stand, 1 walk, 2 sit (before the data's own states)
  nlohmann::json signals = nlohmann::json::array();             // the signals acting in this round
  nlohmann::json constraints_record = nlohmann::json::array();  // what they became
};

// The round's constraints and states from every signal so far: gaze and nods that overlap its
// new frames (eased over infer.guidance_ease_s), moves that start in them (walking for the
// round), imitation that overlaps them; states from infer.state, the signals' postures and
// moves.
RoundDirection signals_to_constraints(const SignalSet& signals, const RoundGeometry& g,
                                      const GuidanceOptions& guidance,
                                      const std::string& default_state);

}  // namespace sa
