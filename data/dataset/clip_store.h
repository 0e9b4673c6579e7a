// The HDF5 clip store that preprocess writes and the trainer reads. Datasets (N clips of K
// frames): motion [N,K,D] f32, audio_self / audio_partner [N,K,A] f32, state [N,K] u8,
// session [N] str, person [N] i32, mirrored [N] u8, start_frame [N] i32, split [N] str,
// partner_xz [N,2] f32 (where the partner stands; absent in older stores),
// stats/motion_mean [D], stats/motion_std [D]; attributes fps, clip_frames, joint_names,
// parents, offsets [J,3] (metres), audio_features, feature_layout; for skeletons with moving
// translations or a chosen root (data/motion/feature_rig.h): translated_joints (names), root_joint
// and source_skeleton (JSON: the hierarchy that generated BVH files are written on).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/dataset/manifest.h"
#include "data/motion/feature_rig.h"
#include "data/motion/motion.h"

namespace sa {

struct StoreMeta {
  int fps = 30;
  int clip_frames = 150;
  int motion_dim = 0;
  int audio_dim = 0;
  std::string audio_features;  // "mel" or "wavlm"
  std::vector<std::string> joint_names;
  std::vector<int32_t> parents;
  std::vector<double> offsets;         // [J, 3] metres
  std::vector<int32_t> translated;     // joints with translation columns (data/motion/features.h)
  std::string root_joint;              // the source joint that is the features' root
  Skeleton source;                     // the source hierarchy; empty: the features' skeleton
  std::string rotation_order = "ZXY";  // the source's rotation channels (generated BVH keep it)
};

// The store's meta for features on `rig` (fps, clip_frames and audio are the caller's).
void set_rig(StoreMeta& meta, const FeatureRig& rig);
// The rig the store's features were made on.
FeatureRig store_rig(const StoreMeta& meta);
// The source hierarchy and root as JSON text, and back (for the store and checkpoints).
std::string source_skeleton_json(const StoreMeta& meta);
void read_source_skeleton_json(StoreMeta& meta, const std::string& json, const std::string& where);

// Clips of one person of one session, appended together.
struct ClipBatch {
  int count = 0;
  int invalid = 0;  // clips left out: a frame the motion file marks not valid (not stored)
  std::vector<float> motion;         // [count, K, D]
  std::vector<float> audio_self;     // [count, K, A]
  std::vector<float> audio_partner;  // [count, K, A]
  std::vector<uint8_t> state;        // [count, K]
  std::vector<std::string> session;
  std::vector<int32_t> person;
  std::vector<uint8_t> mirrored;
  std::vector<int32_t> start_frame;
  std::vector<std::string> split;
  // [count, 2]: the partner's root on the floor (x, z) in the clip's canonical frame at its
  // first frame (metres; NaN: no partner with motion).
  std::vector<float> partner_xz;
};

// What is wrong with the skeleton and clip layout a store or checkpoint declares ("" = nothing):
// joints, parents (each a joint before it), offsets (3 per joint), translated joints, fps and
// clip length. Both readers check this before they trust any size derived from it.
std::string skeleton_meta_problem(const StoreMeta& meta);

// The features' skeleton the store's attributes describe, translated joints included (no end
// sites).
Skeleton store_skeleton(const StoreMeta& meta);

// Streams clips into `path`; statistics accumulate over the train split (mirrored copies
// included). Callers write to a temporary path and rename it (core/fs_util.h).
class ClipStoreWriter {
 public:
  ClipStoreWriter(const std::string& path, const StoreMeta& meta);
  ~ClipStoreWriter();
  void append(const ClipBatch& batch);
  // Writes stats/ and the clip count; returns the number of clips.
  int64_t finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Read access for the trainer and tools.
class ClipStore {
 public:
  explicit ClipStore(const std::string& path);
  ~ClipStore();
  const StoreMeta& meta() const;
  int64_t size() const;
  const std::vector<std::string>& splits() const;
  const std::vector<std::string>& sessions() const;
  std::vector<float> motion_mean() const;
  std::vector<float> motion_std() const;
  // Rows [start, start + count) of "motion", "audio_self" or "audio_partner".
  std::vector<float> read_rows(const std::string& dataset, int64_t start, int64_t count) const;
  std::vector<uint8_t> states() const;
  // [N, 2] (ClipBatch::partner_xz); NaN throughout for a store written before it existed.
  std::vector<float> partner_xz() const;
  // [N]: each clip's partner clip, the other person's clip of the same session, frames and
  // mirroring; -1 where there is none (a person recorded alone, or more than one other).
  std::vector<int64_t> partner_clips() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The manifest's sessions (in its order) whose clips `store` puts in `split` ("test", ...).
std::vector<const SessionEntry*> split_sessions(const Manifest& manifest, const ClipStore& store,
                                                const std::string& split);

}  // namespace sa
