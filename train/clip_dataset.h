// The clip store as training batches: motion normalised with the store's statistics, audio
// streams and motion states, held in memory when the store is small enough.
#pragma once

#include <ATen/core/Tensor.h>

#include <memory>
#include <string>
#include <vector>

#include "data/dataset/clip_store.h"

namespace sa {

struct ClipBatch;

struct TrainBatch {
  at::Tensor motion;         // [B, K, D] normalised
  at::Tensor audio_self;     // [B, K, A]
  at::Tensor audio_partner;  // [B, K, A]
  at::Tensor state;          // [B, K] int64
  at::Tensor
      partner;  // [B, 3] where the partner stands (model/condition_encoder.h), NaN rows: unknown
  // The partner's clip of the same frames (ClipStore::partner_clips), normalised: [B, K, D],
  // zeros where has_partner_motion [B] is false (no partner clip).
  at::Tensor partner_motion, has_partner_motion;
};

class ClipDataset {
 public:
  // Loads `store`; keeps every clip in memory when the store is under cache_mb megabytes.
  // `normalisation`/`std_floor`: how the store's std becomes the one motion is divided by
  // (train/normalisation.h).
  ClipDataset(const std::string& store, int cache_mb, const std::string& normalisation = "dim",
              double std_floor = 0.1);
  ~ClipDataset();

  const StoreMeta& meta() const;
  int64_t size() const;
  // The clip indices of a split ("train", "val", "test").
  std::vector<int64_t> indices(const std::string& split) const;
  // The clips `idx` as a batch; with partner_motion, each one's partner's motion besides.
  TrainBatch batch(const std::vector<int64_t>& idx, bool partner_motion = false) const;
  const at::Tensor& mean() const;  // [D]
  const at::Tensor& std() const;   // [D]

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sa
