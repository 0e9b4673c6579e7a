// Preprocessing (paper appendix "Data Process"): a manifest's BVH and audio -> mirror
// augmentation, 30 fps, 5 s clips canonicalised to start at the origin facing +X, motion
// features, audio features, motion states -> an HDF5 clip store (data/clip_store.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "data/manifest.h"

namespace sa {

struct PreprocessSummary {
  int64_t clips = 0;
  std::map<std::string, int64_t> clips_per_split;
  int motion_dim = 0;
  int audio_dim = 0;
  int sessions = 0;
};

// The split of each session ("train" | "val" | "test"): sessions sorted by id, shuffled with
// `seed`, the first round(n * test) to test, the next round(n * val) to val (at least one each
// when the fraction is > 0 and there are 3 or more sessions), the rest to train.
std::map<std::string, std::string> assign_splits(const Manifest& m, double val_fraction,
                                                 double test_fraction, int64_t seed);

// Writes config.data.store atomically (temporary file + rename).
PreprocessSummary preprocess(const Config& config);

}  // namespace sa
