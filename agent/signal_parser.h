// The Control Signal Parser (paper "Interaction Guided Motion Generation"): module replies
// (prompts/schemas/) -> typed signals for infer/ (scene/signals.h), with a note per decision.
//   clock [hour, minute]  -> radians (agent/mapping.h); a turn is the change of the partner's
//                            direction: turn = current - target, at most 90 degrees a round;
//   movement [angle, cm]  -> metres forward and left in the person's frame, at most 0.4 m;
//   trigger word          -> the start of its first occurrence at or after the round start
//                            and before the round end (agent/transcript.h); not found: the
//                            round start, noted as "trigger_found": false;
//   gaze duration class   -> long 2.15 s, medium 1.4 s, short 0.7 s (the classes' middles;
//                            short is "under 1 s");
//   meshing               -> a nod of 1.0 s by the responder; matching -> imitation of 1.5 s.
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "agent/director.h"
#include "agent/transcript.h"
#include "scene/round_view.h"

namespace sa::agent {

constexpr double kNodSeconds = 1.0;
constexpr double kImitationSeconds = 1.5;
constexpr double kMaxTurnDeg = 90.0;
constexpr double kMaxStepM = 0.4;

double gaze_seconds(const std::string& duration_class);

// The Spatial Relation Planner's reply -> the design's formation, layout and postures.
void parse_scene_design(const nlohmann::json& planner, SceneDesign& design);

// The trigger's time for a round (see above); `note` gets the word, time and whether found.
double trigger_time(const Transcript& t, const std::string& phrase, const RoundView& view,
                    nlohmann::json& note);

// Each returns the signals of one module's reply; `notes` (an array) gets one entry per
// signal or per proposal that gives none.
std::vector<Signal> parse_spatial(const nlohmann::json& reply, const RoundView& view,
                                  nlohmann::json& notes);
std::vector<Signal> parse_gesture(const nlohmann::json& reply, const Transcript& t,
                                  const RoundView& view, nlohmann::json& notes);
std::vector<Signal> parse_gaze(const nlohmann::json& reply, const Transcript& t,
                               const RoundView& view, nlohmann::json& notes);

}  // namespace sa::agent
