// Typed interaction control signals (paper "Interaction Guided Motion Generation"), as the
// Control Signal Parser produces them or as a signals file states them, and the JSON format.
//
//   {"layout": {"theta_deg": 0, "phi_deg": 0, "distance_m": 1.2,        (optional)
//               "posture": {"a": "stand", "b": "sit"}},                  (optional)
//    "signals": [
//      {"type": "gaze",    "person": "a", "start_s": 1.0, "duration_s": 2.0},
//      {"type": "nod",     "person": "b", "start_s": 3.0, "duration_s": 1.0},
//      {"type": "move",    "person": "a", "start_s": 5.0, "forward_m": 0.4, "left_m": 0.0,
//      "turn_deg": 20},
//      {"type": "imitate", "person": "b", "start_s": 6.0, "duration_s": 1.5}]}
//
// gaze: the person looks at the partner's head from start_s for duration_s; nod: head pitch
// oscillation; move: root displacement and turn, in the person's frame at the start of the
// round holding start_s, reached at that round's end (state `walk` for the round); imitate:
// the person copies the partner's upper-body motion around start_s. A `generate` output's
// signals.json (which adds per-round records) reads back as a signals file.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace sa {

enum class SignalType { kGaze, kNod, kMove, kImitate };

struct Signal {
  SignalType type = SignalType::kGaze;
  int person = 0;  // 0 = a, 1 = b
  double start_s = 0;
  double duration_s = 0;
  double forward_m = 0, left_m = 0, turn_deg = 0;  // move
};

struct Layout {
  double theta_deg = 0;  // B's direction seen from A, relative to A's facing (counter-clockwise)
  double phi_deg = 0;    // B's facing relative to facing A straight on
  double distance_m = 1.0;
};

struct SignalSet {
  bool has_layout = false;
  Layout layout;
  std::string posture[2];  // "stand" | "sit" per person; empty: the config's infer.state
  std::vector<Signal> signals;
};

// Reads a signals file; throws InputError naming the file and the entry for a bad value.
SignalSet read_signals(const std::string& path);
std::string signal_type_name(SignalType t);
// The format above: {"layout": {...}, "signals": [...]} (layout always written, with `layout`
// standing in when the set has none).
nlohmann::json signals_to_json(const SignalSet& set, const Layout& layout);
nlohmann::json signal_to_json(const Signal& s);

}  // namespace sa
