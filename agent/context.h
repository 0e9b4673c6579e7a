// The Interaction Context Collector (paper "Dynamic Controller Agent"): the previous round's
// last frame as natural language from templates, for the {previous_motion} of the prompts:
//   "B is at A's 12:10 direction (front), 1.05 m away; A is at B's 11:50 direction (front).
//    A's head points to A's 12:30 (toward B). B's head points to B's 2:00 (away from A)."
#pragma once

#include <string>

#include "agent/mapping.h"
#include "scene/round_view.h"

namespace sa::agent {

// Where `q` lies seen from `p`'s body (counter-clockwise radians in (-pi, pi]).
double partner_angle(const PersonView& p, const PersonView& q);
double distance_between(const PersonView& p, const PersonView& q);
// Where `p`'s head points relative to their body.
double head_angle(const PersonView& p);

std::string describe_view(const RoundView& view);

}  // namespace sa::agent
