// Dataset manifests: the YAML file a user writes for their own data (paths relative to the
// manifest), read into typed entries with every referenced file checked.
//
//   name: mydata
//   length_unit: cm            # cm | m | inch
//   sessions:
//     - id: s01
//       people:                # one or two; a person without bvh has audio only
//         - {bvh: s01_a.bvh, audio: s01_a.wav}
//         - {bvh: s01_b.bvh, audio: s01_b.wav, audio_channel: 0, states: s01_b_states.csv}
//       transcript: s01_words.json   # optional, word level
//       events: s01_events.json      # optional, the interaction events (eval/interaction.h)
//       states: s01_states.csv       # optional, for every person without its own
//       split: test                  # optional: train | val | test (a release's own split;
//                                    # then every session names one)
#pragma once

#include <string>
#include <vector>

#include "data/audio/audio_io.h"

namespace sa {

struct PersonEntry {
  std::string bvh;         // absolute or relative to the working directory; "" = audio only
  std::string audio;       // required
  int audio_channel = -1;  // -1: mono, or the mean of all channels
  std::string states;      // per-frame motion states CSV (data/motion/motion_state.h), optional

  AudioTrack track() const { return {audio, audio_channel}; }
};

struct SessionEntry {
  std::string id;
  std::vector<PersonEntry> people;  // 1 or 2
  std::string transcript;
  std::string events;  // the corpus's interaction events (JSON), optional
  std::string states;  // applies to people without their own
  std::string split;   // "" or train | val | test: the release's own split
};

struct Manifest {
  std::string name;
  std::string length_unit = "cm";
  std::vector<SessionEntry> sessions;
  std::string path;  // the file it was read from

  // Metres per length unit: cm 0.01, m 1, inch 0.0254.
  double metres_per_unit() const;
};

// Reads and validates; throws InputError naming the file and the key (e.g.
// "m.yaml: sessions[1].people[0].bvh: no such file 'x.bvh'").
Manifest read_manifest(const std::string& path);

// Writes `manifest` with paths relative to `path`'s directory (atomically).
void write_manifest(const std::string& path, const Manifest& manifest);

}  // namespace sa
