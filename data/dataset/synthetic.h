// A synthetic dyadic corpus that needs nothing from outside (issue: experiments and the
// quickstart): two people's procedural conversational motion on a built-in 21-joint humanoid
// and their speech, spoken word by word by espeak-ng in two voices from dialogue scripts, so
// every word's timestamps are known exactly. Per session: sNN_a.bvh, sNN_b.bvh (30 fps,
// metres), sNN_a.wav, sNN_b.wav (16 kHz, each person's own voice), sNN_a_states.csv,
// sNN_b_states.csv, sNN_words.json (word level), and one manifest.yaml for all.
//
// Motion: idle sway and breathing in the spine; the speaker's beat gestures (a forward arm
// raise with an elbow bend, alternating hands) on content words; small head beats while
// speaking and a glance away at some line starts; the listener faces the speaker, nods at
// affirming words and with their own backchannels ("mhm", "yeah"); in some sessions one
// person steps toward the other and back (state walk); every fourth session both sit, and in
// every fourth (the second of each four) both pace toward each other and back all session
// (mostly walk), so a stratified split finds standing, sitting and walking sessions.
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
};

// The built-in skeleton (metres, faces +Z, left is +X, arms down at rest).
Skeleton synthetic_skeleton();

// Writes the corpus into `dir` and returns the manifest's path. Needs espeak-ng on PATH
// (InputError otherwise). Progress is shown per session.
std::string write_synthetic_corpus(const std::string& dir, const SyntheticOptions& options);

}  // namespace sa
