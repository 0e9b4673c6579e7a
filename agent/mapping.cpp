#include "agent/mapping.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sa::agent {
namespace {

constexpr const char* kDirections[] = {"front", "front_right", "right", "back_right",
                                       "back",  "back_left",   "left",  "front_left"};
constexpr const char* kFormations[] = {"vis_a_vis", "l_shaped", "side_by_side"};
constexpr const char* kDistances[] = {"interpersonal", "social", "public"};

double wrap(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;  // (-pi, pi]
}

std::string normalise(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (c == '-' || c == ' ') c = '_';
  }
  if (s == "vis_à_vis" || s == "visavis" || s == "face_to_face") return "vis_a_vis";
  if (s == "l_shape" || s == "lshaped") return "l_shaped";
  if (s == "side_by_side_" || s == "sidebyside") return "side_by_side";
  return s;
}

template <typename Enum, size_t N>
std::optional<Enum> parse_name(const char* const (&names)[N], const std::string& s) {
  std::string n = normalise(s);
  for (size_t i = 0; i < N; ++i) {
    if (n == names[i]) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

double clock_to_radians(const Clock& c) {
  double hours = (c.hour % 12) + c.minute / 60.0;
  return wrap(-hours / 12.0 * 2 * M_PI);
}

Clock radians_to_clock(double angle) {
  double hours = -wrap(angle) / (2 * M_PI) * 12.0;
  if (hours < 0) hours += 12.0;
  int minutes = static_cast<int>(std::lround(hours * 60)) % (12 * 60);
  Clock c{minutes / 60, minutes % 60};
  if (c.hour == 0) c.hour = 12;
  return c;
}

std::string clock_text(const Clock& c) { return fmt::format("{}:{:02d}", c.hour, c.minute); }

Direction direction_of(const Clock& c) {
  double hours = (c.hour % 12) + c.minute / 60.0;            // 0 .. 12, 0 = ahead
  double from_front = std::fmod(hours + 0.75 + 12.0, 12.0);  // front spans [0, 1.5)
  return static_cast<Direction>(static_cast<int>(from_front / 1.5) % 8);
}

std::pair<double, double> clock_span(Direction d) {
  double from = 11.25 + 1.5 * static_cast<int>(d);
  if (from > 12) from -= 12;
  double to = from + 1.5;
  if (to > 12) to -= 12;
  return {from, to};
}

Clock clock_centre(Direction d) {
  double h = std::fmod(12.0 + 1.5 * static_cast<int>(d), 12.0);
  int minutes = static_cast<int>(std::lround(h * 60));
  Clock c{minutes / 60, minutes % 60};
  if (c.hour == 0) c.hour = 12;
  return c;
}

std::string direction_name(Direction d) { return kDirections[static_cast<int>(d)]; }
std::optional<Direction> parse_direction(const std::string& s) {
  return parse_name<Direction>(kDirections, s);
}
std::string formation_name(Formation f) { return kFormations[static_cast<int>(f)]; }
std::optional<Formation> parse_formation(const std::string& s) {
  return parse_name<Formation>(kFormations, s);
}
std::string distance_class_name(DistanceClass c) { return kDistances[static_cast<int>(c)]; }
std::optional<DistanceClass> parse_distance_class(const std::string& s) {
  return parse_name<DistanceClass>(kDistances, s);
}

std::pair<double, double> distance_range(DistanceClass c) {
  switch (c) {
    case DistanceClass::kInterpersonal:
      return {0.5, 0.7};
    case DistanceClass::kSocial:
      return {0.7, 1.2};
    case DistanceClass::kPublic:
      return {1.2, 2.0};
  }
  return {0.7, 1.2};
}

double distance_for(DistanceClass c, double metres) {
  auto [lo, hi] = distance_range(c);
  if (!(metres > 0)) return 0.5 * (lo + hi);
  return std::clamp(metres, lo, hi);
}

std::pair<Clock, Clock> formation_clocks(Formation f, bool to_left) {
  switch (f) {
    case Formation::kVisAVis:
      return {{12, 0}, {12, 0}};
    case Formation::kLShaped:
      return to_left ? std::pair<Clock, Clock>{{10, 30}, {1, 30}}
                     : std::pair<Clock, Clock>{{1, 30}, {10, 30}};
    case Formation::kSideBySide:
      return to_left ? std::pair<Clock, Clock>{{9, 0}, {3, 0}}
                     : std::pair<Clock, Clock>{{3, 0}, {9, 0}};
  }
  return {{12, 0}, {12, 0}};
}

Formation formation_of(const Layout& layout) {
  const double theta = std::abs(std::remainder(layout.theta_deg, 360.0));
  if (theta < 22.5) return Formation::kVisAVis;
  if (theta < 67.5) return Formation::kLShaped;
  return Formation::kSideBySide;
}

DistanceClass distance_class_of(double metres) {
  if (metres < distance_range(DistanceClass::kSocial).first) return DistanceClass::kInterpersonal;
  if (metres <= distance_range(DistanceClass::kSocial).second) return DistanceClass::kSocial;
  return DistanceClass::kPublic;
}

Layout layout_from_clocks(const Clock& b_from_a, const Clock& a_from_b, double distance_m) {
  Layout l;
  l.theta_deg = clock_to_radians(b_from_a) * 180 / M_PI;
  l.phi_deg = clock_to_radians(a_from_b) * 180 / M_PI;
  l.distance_m = distance_m;
  return l;
}

std::pair<double, double> movement_to_metres(double angle_deg, double distance_cm) {
  double a = angle_deg * M_PI / 180, d = distance_cm / 100.0;
  return {d * std::cos(a), -d * std::sin(a)};
}

}  // namespace sa::agent
