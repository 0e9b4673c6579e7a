#include "infer/round_constraints.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "core/smoothing.h"

namespace sa {
namespace {

constexpr double kImitationLeadS = 0.5;  // imitation starts this long before the trigger

int state_of(const std::string& name) { return name == "walk" ? 1 : name == "sit" ? 2 : 0; }

const char* person_name(int p) { return p ? "b" : "a"; }

// A move starting in the round's new frames: the displacement from where the person stands at
// the first new frame, reached at the window's last frame; walking for the round (paper
// "Interaction Guided Motion Generation").
void add_move(const Signal& s, const RoundGeometry& g, RoundDirection& d) {
  const int p = s.person;
  RoundConstraints& c = d.constraints[p];
  const double h = g.heading_canonical[p];
  const Eigen::Vector2d base = g.root_canonical[p];
  const Eigen::Vector2d fwd(std::cos(h), -std::sin(h)), left(-std::sin(h), -std::cos(h));
  c.root = true;
  c.root_frame = g.frames - 1;
  c.root_from = g.first_new;
  c.root_start = base;
  c.root_start_yaw = h;
  c.root_xz = base + s.forward_m * fwd + s.left_m * left;
  c.root_yaw = h + s.turn_deg * M_PI / 180;
  d.state[p] = 1;
  d.signals.push_back({{"type", "move"}, {"person", person_name(p)}, {"start_s", s.start_s}});
  const Eigen::Vector3d world =
      g.place[p].to_world(Eigen::Vector3d(c.root_xz.x(), 0, c.root_xz.y()));
  d.constraints_record.push_back({{"person", person_name(p)},
                                  {"root_frame", c.root_frame},
                                  {"root_xz", {c.root_xz.x(), c.root_xz.y()}},
                                  {"root_yaw_deg", c.root_yaw * 180 / M_PI},
                                  {"world_frame", g.start + c.root_frame},
                                  {"world_xz", {world.x(), world.z()}},
                                  {"world_yaw_deg", (c.root_yaw + g.place[p].yaw) * 180 / M_PI}});
}

// Gaze at the partner's head, or a nod (about the gaze direction while a gaze holds, else
// about straight ahead), on frames [f0, f1) of the window eased out over `ease` frames.
void add_head(const Signal& s, const SignalSet& all, const RoundGeometry& g, int f0, int f1,
              int ease, const GuidanceOptions& guidance, RoundDirection& d) {
  const int p = s.person;
  RoundConstraints& c = d.constraints[p];
  const Placement &mine = g.place[p], &theirs = g.place[1 - p];
  const Eigen::Vector3d own = mine.to_canonical(g.head_world[p]);
  const Eigen::Vector3d to_partner = (mine.to_canonical(g.head_world[1 - p]) - own).normalized();
  Eigen::Vector3d base = s.type == SignalType::kGaze ? to_partner : Eigen::Vector3d(1, 0, 0);
  if (s.type == SignalType::kNod) {
    for (const Signal& o : all.signals) {
      if (o.type == SignalType::kGaze && o.person == p && o.start_s <= s.start_s &&
          o.start_s + o.duration_s >= s.start_s)
        base = to_partner;
    }
  }
  const int from = std::max(f0, g.first_new), to = std::min(f1 + ease, g.frames);
  if (s.type == SignalType::kGaze) {
    // Partner canonical -> own canonical: R(yaw_q - yaw_p), R(-yaw_p) (s_q - s_p).
    c.partner_yaw = theirs.yaw - mine.yaw;
    c.partner_shift = mine.direction_to_canonical(theirs.shift - mine.shift);
    // Several gaze signals in one window: their union.
    const bool first = c.gaze_frames.empty();
    c.gaze_from = first ? f0 : std::min(c.gaze_from, f0);
    c.gaze_to = first ? f1 : std::max(c.gaze_to, f1);
    c.gaze_ease = ease;
    for (int f = from; f < to; ++f) {
      c.gaze_frames.push_back(f);
      c.gaze_weights.push_back(constraint_weight(f, f0, f1, ease));
    }
  } else {
    const Eigen::Vector3d lateral = base.cross(Eigen::Vector3d::UnitY()).normalized();
    for (int f = from; f < to; ++f) {
      const double angle = nod_pitch(f - f0, f1 - f0, g.fps, guidance.nod_deg, guidance.nod_hz);
      c.head_frames.push_back(f);
      c.head_targets.push_back(Eigen::AngleAxisd(angle, lateral) * base);
      c.head_weights.push_back(constraint_weight(f, f0, f1, ease));
      c.nod_pitch.push_back(angle);
    }
  }
  d.signals.push_back({{"type", signal_type_name(s.type)},
                       {"person", person_name(p)},
                       {"start_s", s.start_s},
                       {"duration_s", s.duration_s}});
  d.constraints_record.push_back({{"person", person_name(p)},
                                  {"head_frames", {from, std::min(f1, g.frames)}},
                                  {"eased_to", to},
                                  {"kind", signal_type_name(s.type)},
                                  {"target_first", {base.x(), base.y(), base.z()}}});
}

void add_imitation(const Signal& s, const RoundGeometry& g, int f0, int f1, int cutoff,
                   RoundDirection& d) {
  const int p = s.person;
  RoundConstraints& c = d.constraints[p];
  c.imitate_from = std::max(g.first_new, f0 - static_cast<int>(kImitationLeadS * g.fps));
  c.imitate_to = std::min(g.frames, std::max(f1, f0 + 1));
  d.signals.push_back({{"type", "imitate"},
                       {"person", person_name(p)},
                       {"start_s", s.start_s},
                       {"duration_s", s.duration_s}});
  d.constraints_record.push_back({{"person", person_name(p)},
                                  {"imitate_frames", {c.imitate_from, c.imitate_to}},
                                  {"cutoff_t", cutoff}});
}

}  // namespace

RoundDirection signals_to_constraints(const SignalSet& signals, const RoundGeometry& g,
                                      const GuidanceOptions& guidance,
                                      const std::string& default_state) {
  RoundDirection d;
  for (int p = 0; p < 2; ++p) {
    d.state[p] = state_of(signals.posture[p].empty() ? default_state : signals.posture[p]);
  }
  const int ease = static_cast<int>(std::lround(guidance.ease_s * g.fps));
  for (const Signal& s : signals.signals) {
    const int f0 = static_cast<int>(std::lround(s.start_s * g.fps)) - g.start;
    const int f1 = f0 + static_cast<int>(std::lround(s.duration_s * g.fps));
    const bool starts_here = f0 >= g.first_new && f0 < g.frames;  // rounds' new frames are apart
    const bool overlaps = f1 > g.first_new && f0 < g.frames;
    const bool eased_overlap = f1 + ease > g.first_new && f0 < g.frames;
    if (s.type == SignalType::kMove && starts_here) {
      add_move(s, g, d);
    } else if ((s.type == SignalType::kGaze || s.type == SignalType::kNod) && eased_overlap) {
      add_head(s, signals, g, f0, f1, ease, guidance, d);
    } else if (s.type == SignalType::kImitate && overlaps) {
      add_imitation(s, g, f0, f1, guidance.imitation_cutoff, d);
    }
  }
  return d;
}

double nod_pitch(int f, int frames, double fps, double degrees, double hz) {
  if (f < 0 || f >= frames || frames <= 0) return 0.0;
  const double half = std::sin(M_PI * (f + 0.5) / frames);
  return degrees * M_PI / 180 * half * half * std::sin(2 * M_PI * hz * f / fps);
}

double constraint_weight(int f, int f0, int f1, int ease) {
  if (ease <= 0) return f >= f0 && f < f1 ? 1.0 : 0.0;
  if (f < f0 || f >= f1 + ease) return 0.0;
  const double in = smoothstep(double(f - f0 + 1) / ease);
  const double out = f < f1 ? 1.0 : 1.0 - smoothstep(double(f - f1 + 1) / ease);
  return std::min(in, out);
}

}  // namespace sa
