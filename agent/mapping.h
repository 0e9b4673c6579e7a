// The Spatial Relation Planner's and Predictor's mapping rules (paper appendix "Mapping Rules
// for Quantitative Conversion" and the Spatial Relation Predictor prompt), as facts:
//   clock directions: 12:00 straight ahead, 3:00 right, 9:00 left; an angle is
//     counter-clockwise seen from above (left positive), in (-pi, pi];
//   the eight relative directions each span 1.5 clock hours (front 11:15-12:45, front-right
//     12:45-2:15, ... front-left 9:45-11:15);
//   Hall's distance classes: interpersonal 0.5-0.7 m, social 0.7-1.2 m, public 1.2-2.0 m;
//   F-formations: vis-a-vis (each straight in front of the other), L-shaped (B front-left of
//     A and A front-right of B, or mirrored), side-by-side (B directly left of A and A directly
//     right of B, or mirrored);
//   movements [angle, cm]: the angle clockwise from straight ahead (front-right 0-45 deg,
//     back-right 135-180, back-left 180-225, front-left 315-360), small steps 10-20 cm,
//     significant displacements 20-40 cm.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "scene/signals.h"

namespace sa::agent {

enum class Direction {
  kFront,
  kFrontRight,
  kRight,
  kBackRight,
  kBack,
  kBackLeft,
  kLeft,
  kFrontLeft
};
enum class Formation { kVisAVis, kLShaped, kSideBySide };
enum class DistanceClass { kInterpersonal, kSocial, kPublic };

struct Clock {
  int hour = 12;   // 1..12
  int minute = 0;  // 0..59
};

// Clock direction -> counter-clockwise angle in (-pi, pi] (12:00 -> 0, 9:00 -> +pi/2).
double clock_to_radians(const Clock& c);
// The nearest clock reading of an angle.
Clock radians_to_clock(double angle);
std::string clock_text(const Clock& c);  // "10:05"

// The relative direction holding a clock reading, and the span [from, to) of a direction in
// clock hours (front: 11.25 .. 12.75, wrapping past 12).
Direction direction_of(const Clock& c);
std::pair<double, double> clock_span(Direction d);
Clock clock_centre(Direction d);

std::string direction_name(Direction d);                       // "front_right"
std::optional<Direction> parse_direction(const std::string&);  // accepts "front-right" too
std::string formation_name(Formation f);                       // "vis_a_vis"
std::optional<Formation> parse_formation(const std::string&);
std::string distance_class_name(DistanceClass c);
std::optional<DistanceClass> parse_distance_class(const std::string&);

// The metric range of a distance class, and the value a class gives a requested distance
// (clamped into the range; the range's middle when `metres` is not positive).
std::pair<double, double> distance_range(DistanceClass c);
double distance_for(DistanceClass c, double metres);

// The canonical clock readings of a formation: where B is seen from A and A from B.
// `to_left`: for L-shaped and side-by-side, B on A's left (else on A's right).
std::pair<Clock, Clock> formation_clocks(Formation f, bool to_left = true);

// The formation a layout is nearest: by where B is seen from A, vis-a-vis within 22.5 degrees
// of ahead, L-shaped to 67.5, side by side beyond (a capture's own placement, read as the
// Scene Designer would have named it).
Formation formation_of(const Layout& layout);
// The distance class whose range holds `metres` (the nearer range outside them all; social
// where two ranges meet).
DistanceClass distance_class_of(double metres);

// A layout (scene/signals.h: theta = B seen from A, phi = A seen from B) from clock readings.
Layout layout_from_clocks(const Clock& b_from_a, const Clock& a_from_b, double distance_m);

// A movement [angle clockwise from ahead in degrees, distance in cm] -> metres forward and left.
std::pair<double, double> movement_to_metres(double angle_deg, double distance_cm);

}  // namespace sa::agent
