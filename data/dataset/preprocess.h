// Preprocessing (paper appendix "Data Process"): a manifest's BVH and audio -> mirror
// augmentation, 30 fps, 5 s clips canonicalised to start at the origin facing +X, motion
// features, audio features, motion states -> an HDF5 clip store (data/dataset/clip_store.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "data/dataset/manifest.h"
#include "data/motion/feature_rig.h"
#include "data/motion/motion.h"
#include "data/motion/motion_state.h"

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
// With `strata` (session id -> its dominant motion state), whole sessions are stratified: the
// order that test and val take from deals one session of each stratum in turn (strata in name
// order, each shuffled with `seed`), keeping each stratum's last session for train, so a test
// split of n sessions covers min(n, strata with two or more sessions) states.
std::map<std::string, std::string> assign_splits(
    const Manifest& m, double val_fraction, double test_fraction, int64_t seed,
    const std::map<std::string, std::string>& strata = {});

// The manifest's own splits (sessions' `split`), or empty when none names one; InputError when
// only some do.
std::map<std::string, std::string> manifest_splits(const Manifest& m);

struct PersonMotion {
  Motion motion;                    // at data.fps, in metres
  std::vector<MotionState> states;  // per frame: the states file, or derived from the motion
  std::string states_file;          // the file they came from ("" when derived)
  double source_fps = 0;            // the BVH's own rate (the states file's frames are at it)
  std::vector<bool> valid;          // per frame at data.fps: the file marks it valid (Seamless)
};

// A person's motion file as read (a BVH as Blender reads it, scaled to metres by the manifest's
// unit; an SMPL .npz, data/dataset/motion_file.h, in metres) and resampled to data.fps;
// `source_fps` gets the file's own rate, `valid` which frames (at data.fps) the file marks valid.
Motion load_source_motion(const Config& config, const Manifest& manifest, const PersonEntry& person,
                          double* source_fps = nullptr, std::vector<bool>* valid = nullptr);

// InputError naming both files when `s` is not `ref`'s hierarchy (joints, parents and, with
// `channels`, which joints below the root have position channels).
void check_same_skeleton(const Skeleton& s, const std::string& file, const Skeleton& ref,
                         const std::string& ref_file, bool channels = true);

// Person `i` of `session` as preprocessing reads them: the source motion folded onto `rig`
// (data/motion/feature_rig.h), states from the person's or session's file, else derived.
PersonMotion load_person_motion(const Config& config, const Manifest& manifest,
                                const SessionEntry& session, size_t i, const FeatureRig& rig);

// Writes config.data.store atomically (temporary file + rename).
PreprocessSummary preprocess(const Config& config);

}  // namespace sa
