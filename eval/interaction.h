// Whether two people respond to each other (eval/README.md "Interaction"): gaze at the partner
// while listening, nods (their rate, whether they come while the partner talks, and whether
// they fall where the corpus's real listener nodded), imitation (the lagged correlation of
// the two people's upper-body motion), and strokes where the corpus's listener repeated the
// partner's. Per clip of eval.clip_frames, like the motion metrics,
// so each gets a value, per-clip values and a 95% interval.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "data/motion/joint_sets.h"
#include "data/motion/motion.h"

namespace sa::eval {

struct InteractionOptions {
  double gaze_within_deg = 20;  // the head's facing within this of the partner's head
  double nod_min_deg = 5;       // a nod's dip below both neighbouring peaks of head pitch
  double nod_min_hz = 1, nod_max_hz = 3;
  double nod_listen_before_s = 0.5, nod_listen_after_s = 0.25;  // "while the partner talks"
  double nod_match_s = 0.6;  // a nod within this of a corpus nod event matches it
  // A person listens while they do not talk and the partner talks now or did within this long
  // (a nod in the pause after the partner's phrase is a listener's).
  double listen_hold_s = 1.0;
  // The partner's phrase ends (a stretch of talk of phrase_min_s or more ends): a nod starting
  // within [end, end + 2 nod_match_s] answers it (the window of an event's match, after it).
  double phrase_min_s = 0.6;
  // Chance: the same nods moved round the clip by this many shifts spread over [2 nod_match_s,
  // clip - 2 nod_match_s], the recall of each averaged (random dips at the nods' own rate).
  int chance_shifts = 8;
  double imitation_min_lag_s = 1, imitation_max_lag_s = 3;
  // A stroke: a peak of the faster hand's speed relative to the root at stroke_min_speed_mps or
  // more, with no faster peak within stroke_apart_s. A corpus mirror event (the listener repeats
  // the partner's stroke) is matched by a stroke within mirror_match_s of its middle.
  double stroke_min_speed_mps = 0.5, stroke_apart_s = 0.3, mirror_match_s = 0.6;
  double speech_gap_s = 0.3;  // one speaker's words closer than this are one stretch of talk
};

// One session's two people as a system moved them, in world coordinates at `fps`, with the
// session's speech: per frame whether each person talks, and the corpus's nod events (starts,
// seconds) for each person (empty when the corpus has none: no nod recall).
struct InteractionInput {
  std::string id;
  const Motion* motion[2] = {nullptr, nullptr};
  std::vector<uint8_t> talking[2];
  std::vector<double> nod_events[2];
  std::vector<double> mirror_events[2];  // the middles of the corpus's mirror events (seconds)
};

// The angle between two directions projected on the floor (radians, in [0, pi]).
double horizontal_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The recall of `events` in [lo, hi) seconds by `nods` (an event matched by a nod within
// `match_s`), the nods first moved round [lo, hi) by `shift` seconds; events counts them
// (0: NaN).
struct Recall {
  int events = 0, matched = 0;
};
Recall nod_event_recall(const std::vector<double>& nods, const std::vector<double>& events,
                        double lo, double hi, double match_s, double shift = 0);

// The ends (seconds) of the runs of `talking` (per frame) that last at least min_s.
std::vector<double> phrase_ends(const std::vector<uint8_t>& talking, double fps, double min_s);

// Per frame, whether `speaker` talks: a word's [start, end), gaps under `gap_s` between one
// speaker's words filled. `words`: (speaker, start, end).
struct TimedSpan {
  int speaker = 0;
  double start = 0, end = 0;
};
std::vector<uint8_t> talking_frames(const std::vector<TimedSpan>& words, int speaker, int frames,
                                    double fps, double gap_s);

// Nods in a head-pitch curve (degrees, positive down, one value per frame): a dip of at least
// nod_min_deg below the highest point on either side within half a cycle at nod_min_hz, its
// half-periods each in [1 / (2 max_hz), 1 / (2 min_hz)]; dips less than 1 / min_hz apart are
// one nod. Returns each nod's start (the peak before the first dip), in seconds.
std::vector<double> detect_nods(const std::vector<double>& pitch_deg, double fps,
                                const InteractionOptions& o = {});

// Strokes in a hand-speed curve (m/s, one value per frame): its peaks at stroke_min_speed_mps or
// more, each without a faster one within stroke_apart_s (seconds).
std::vector<double> detect_strokes(const std::vector<double>& speed, double fps,
                                   const InteractionOptions& o = {});

// The Pearson correlation of a[from_a, from_a + n) and b[from_b, from_b + n); 0 when either is
// constant.
double correlation(const Eigen::VectorXd& a, int64_t from_a, const Eigen::VectorXd& b,
                   int64_t from_b, int64_t n);

// Per clip of one session: the interaction values (NaN where the clip has none: no listening
// frames, no nods, no events).
struct InteractionClip {
  std::string id;
  double gaze = NAN;                // fraction of listening frames looking at the partner
  double gaze_angle = NAN;          // mean horizontal angle to the partner on listening frames, °
  double nod_rate = 0;              // nods per minute, per person
  double nods_listening = NAN;      // fraction of the nods made while the partner talks
  double nod_recall = NAN;          // fraction of the corpus's nod events the motion nods at
  double nod_recall_chance = NAN;   // ... by the same nods at shifted times
  double listening_nod_rate = NAN;  // nods per listening minute (InteractionOptions)
  double phrase_recall = NAN;       // fraction of the partner's phrase ends nodded after
  double phrase_recall_chance = NAN;  // ... by the same nods at shifted times
  double imitation = NAN;             // the upper-body speeds' correlation at the session's lag
  double imitation_lag_s = NAN;       // the session's lag (+: B follows A)
  double mirror_recall = NAN;  // fraction of the corpus's mirror events the motion strokes at
  double mirror_recall_chance = NAN;  // ... by the same strokes at shifted times
};

// The clips of one session. `head_facing` the head's facing in its own frame (the body's rest
// forward, or evaluate's head axis of the mean pose, data/motion/head_axis.h); from `js` the
// gaze joint (head), the upper-body joints and the root.
std::vector<InteractionClip> interaction_clips(const InteractionInput& in, const JointSets& js,
                                               const Eigen::Vector3d& head_facing, int clip_frames,
                                               const InteractionOptions& o = {});

// A system's values: each the mean of its clips' values (those that have one), with a
// bootstrap 95% interval over clips (`draws`, `seed`) and the per-clip values.
nlohmann::json interaction_score(const std::vector<InteractionClip>& clips, int draws,
                                 uint64_t seed);

// The interaction metrics of a system without a session with both people's motion: every
// value null, marked "not_applicable" with the reason.
nlohmann::json interaction_not_applicable();

// The starts of `person`'s (0 a, 1 b) nod events in a corpus events file
// (data/dataset/synthetic.h); InputError naming the file for bad content.
std::vector<double> read_nod_events(const std::string& path, int person);
// The middles of `person`'s mirror events (InteractionInput::mirror_events), the same way.
std::vector<double> read_mirror_events(const std::string& path, int person);

// Moves `m` rigidly (a turn about the vertical and a shift on the floor) so that its first
// frame's root stands where `ref`'s does, facing the same way.
void place_like(Motion& m, const Motion& ref, const Eigen::Vector3d& forward_local);

// The "Interaction" table of metrics.md: one row per system that has an "interaction" entry
// (and one for its "interaction_unrelated"); empty when none has.
std::string interaction_markdown(const nlohmann::json& metrics);

}  // namespace sa::eval
