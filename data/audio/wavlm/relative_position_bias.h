// WavLM's gated relative position bias (Chen et al. 2022, "WavLM", section 3.2): relative
// offsets bucketed (exact up to a quarter of the buckets, logarithmic beyond, up to
// max_distance), a learned bias per bucket and head, and a per-frame gate computed from
// the attention input.
#pragma once

#include <ATen/core/Tensor.h>

namespace sa {

// The bucket of each key-minus-query offset: [Tq, Tk] int64. Half of `num_buckets` for
// offsets <= 0, half for > 0; within a half, offsets below a quarter of num_buckets are
// exact, larger ones log-spaced up to max_distance, then clamped to the last bucket.
at::Tensor relative_position_buckets(int64_t query_len, int64_t key_len, int64_t num_buckets,
                                     int64_t max_distance);

// The bucket of a single offset (the same rule), for tests and documentation.
int64_t relative_position_bucket(int64_t offset, int64_t num_buckets, int64_t max_distance);

// gate = a * (b * c - 1) + 2 with a, b = sigmoid of the two sums of pairs of four of the
// projected head features. heads: [B, H, T, head_dim] the attention input split in heads;
// proj: the gate's linear map output [B, H, T, 8]; c: [1, H, 1, 1]. Returns [B, H, T, 1].
at::Tensor relative_position_gate(const at::Tensor& proj, const at::Tensor& c);

}  // namespace sa
