// A synthetic dyadic corpus that needs nothing from outside (issue: experiments and the
// quickstart): two people's procedural conversational motion on a built-in 21-joint humanoid
// and their speech, spoken word by word by espeak-ng in two voices from dialogue scripts, so
// every word's timestamps are known exactly. Per session: sNN_a.bvh, sNN_b.bvh (30 fps,
// metres), sNN_a.wav, sNN_b.wav (16 kHz, each person's own voice), sNN_a_states.csv,
// sNN_b_states.csv, sNN_words.json (word level), sNN_events.json, and one manifest.yaml for all.
//
// Motion: idle sway and breathing in the spine; the speaker's beat gestures (a forward arm
// raise with an elbow bend, alternating hands) on content words; small head beats while
// speaking. The two people respond to each other, and every response is written as an event
// with its times (sNN_events.json, the manifest's `events`): the listener turns the chest, neck
// and head toward the speaker 0.3-0.7 s after each line starts (gaze), nods at their own
// backchannels ("mhm", "yeah"), at the speaker's affirming words and at some line ends (nod;
// SyntheticOptions::listener_cue pause: at the speaker's phrase ends instead, no backchannels),
// and in some sessions repeats the speaker's gestures with the other hand 1-3 s later
// (mirror); the new speaker glances away at some turn changes (turn). Formations: face to face,
// L-shaped and side by side (the partner 0, 45 or 90 degrees off each body's forward; a speaker
// looks 45% of the way toward the partner, a listener 85%). In some sessions one person steps
// forward and back (state walk); every fourth session both sit, and in every fourth (the second
// of each four) both pace forward and back all session (mostly walk), so a stratified split
// finds standing, sitting and walking sessions, each in more than one formation.
#pragma once

#include <cstdint>
#include <string>

#include "data/motion/motion.h"

namespace sa {

struct SyntheticOptions {
  int sessions = 4;
  double seconds = 60.0;  // per session
  uint64_t seed = 0;
  double distance = 1.2;  // metres between the two people at the start
  std::string voice_a = "en-us", voice_b = "en-gb";
  int words_per_minute = 165;
  // The listener's rules (issue 46: a corpus whose rules the director was not written for).
  //   word:  nods at the speaker's affirming words (+0.2 s), at their own backchannel words and
  //          at half the line ends (+0.1 s); backchannels spoken in long lines.
  //   pause: nods nod_delay_s after each of the speaker's phrase ends (a line ends in a pause,
  //          and a long line pauses once in its middle), with probability nod_probability; no
  //          backchannel words, no word cue.
  std::string listener_cue = "word";
  double nod_delay_s = 0.25;     // pause: after the phrase's last word
  double nod_probability = 1.0;  // pause: the share of phrase ends nodded at
  double nod_deg = 10.0;         // the nod's pitch at its middle
  double nod_hz = 2.0;           // its oscillation
  double nod_seconds = 1.0;      // its length
  double gaze_latency_s = 0.3;   // the listener turns to the speaker this long after a line
  double gaze_jitter_s = 0.4;    // starts, plus up to this much (uniform)
  // Which sessions' listeners repeat the speaker's strokes: some (six of every twelve, nothing
  // in the input marks which), all or none; and the lag (0: one a session, drawn from 1-3 s).
  // A corpus where every listener mirrors at one lag asks whether a model learns a lagged
  // repeat at all, apart from which sessions have it (docs/generation.md).
  std::string mirror_sessions = "some";
  double mirror_lag_s = 0;
};

// The built-in skeleton (metres, faces +Z, left is +X, arms down at rest).
Skeleton synthetic_skeleton();

// Writes the corpus into `dir` and returns the manifest's path. Needs espeak-ng on PATH
// (InputError otherwise). Progress is shown per session.
std::string write_synthetic_corpus(const std::string& dir, const SyntheticOptions& options);

}  // namespace sa
