// Dataset adapters: scan a released dataset's folder and write a manifest (data/manifest.h).
// File-name patterns are configurable because releases differ; a pattern is a path relative
// to the root with placeholders in braces.
#pragma once

#include <string>
#include <vector>

#include "data/manifest.h"

namespace sa {

struct AdapterOptions {
  std::string layout;  // photoreal | interact
  std::string root;
  std::string length_unit = "cm";
  // Photoreal (audio2photoreal): {speaker}/{scene}; 48 kHz stereo audio, channel 0 the
  // recorded person, channel 1 the partner; the body converted to BVH beside it.
  std::string photoreal_audio = "{speaker}/{scene}_audio.wav";
  std::string photoreal_bvh = "{speaker}/{scene}_body_pose.bvh";
  std::vector<std::string> speakers;  // only these speakers (empty: all)
  // InterAct: per sequence {seq}, one BVH, WAV and state annotation per person {person}.
  std::string interact_bvh = "{seq}/{person}.bvh";
  std::string interact_audio = "{seq}/{person}.wav";
  std::string interact_states = "{seq}/{person}_states.csv";
  std::vector<std::string> interact_people = {"A", "B"};
};

// Throws InputError when the root is missing or nothing matches the patterns.
Manifest build_manifest(const AdapterOptions& options);

// Every file under `root` whose relative path matches `pattern`; each match's placeholder
// values in the order they appear in the pattern. `choices[name]` restricts a placeholder.
struct PatternMatch {
  std::string path;
  std::vector<std::string> values;
};
std::vector<PatternMatch> match_pattern(
    const std::string& root, const std::string& pattern,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& choices = {});

}  // namespace sa
