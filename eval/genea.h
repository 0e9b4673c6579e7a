// The GENEA Challenge's numerical evaluation (the genea_numerical_evaluations scripts used for
// the GENEA 2022 and 2023 tables), computed the way those scripts compute it, so a figure here
// can be set beside a published one (eval/README.md "GENEA's numerical evaluation" cites each
// definition). A sequence is one person's file: every joint's world position (End Sites
// excluded) in centimetres at 30 fps (a file at a whole multiple of 30 fps keeps every k-th
// frame, as GENEA's down-sampler; any other rate is resampled).
//   average acceleration (jerk): per joint, the norm of the 2nd (3rd) frame difference averaged
//     over frames, times 30² (30³); the sequence's figure is the mean over joints; a system's
//     is the mean and standard deviation (population) over its sequences.
//   histograms of moving distance: per frame and joint (the fixed hips left out), the norm of
//     the 1st (2nd) difference times 30 (30²), counted in bins of `bin_width` from 0 to
//     `bin_max` (NumPy's histogram: half-open bins, the last closed; values past the last edge
//     are not counted, and are reported as such), summed over joints and sequences.
//   Hellinger distance of a system's histogram to the real motion's: sqrt(1 - Σ sqrt(p q)) of
//     the normalised counts.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa::eval {

struct GeneaOptions {
  double bin_width = 0.05;  // cm/s (cm/s² for acceleration): GENEA's published tables
  double bin_max = 49;      // the last bin edge (GENEA's scripts)
  // The scripts to the letter (eval.genea_literal): the histograms slice columns [:, 8:] of the
  // flattened [frames, 3 x joints] positions (2⅔ joints cut, the rest read in triplets from
  // column 8: a joint's z with the next one's x and y; the last column left over), where the
  // default leaves out the fixed hips' joints whole.
  bool literal = false;
};

// The first column the literal histograms read (GENEA's `[:, 8:]`).
constexpr int kGeneaLiteralFirstColumn = 8;

// The joints GENEA's histograms leave out as "the fixed hips": the root and the chain of single
// children under it down to the first joint that branches (Hips here; body_world and b_root on
// the Talking With Hands rig).
std::vector<int> genea_fixed_hips(const Skeleton& skeleton);

// One sequence's joint positions in centimetres at 30 fps, [frames][joints] flattened.
struct GeneaSequence {
  int frames = 0, joints = 0;
  std::vector<Eigen::Vector3d> positions;
  bool resampled = false;  // its rate was not a whole multiple of 30 fps
};

// `motion` in metres. `literal`: as PyMO's down-sampler (`values[0:-1:rate]`), the last frame
// dropped, even at 30 fps.
GeneaSequence genea_sequence(const Motion& motion, bool literal = false);

// The sequence's average acceleration (`order` 2, cm/s²) or jerk (3, cm/s³): the per-joint
// means of the difference norms, averaged over joints.
double genea_average(const GeneaSequence& s, int order);

// Bin counts of the 1st (velocity) or 2nd (acceleration) difference norms over every sequence
// and every joint but `skip` (o.literal: every column triplet from column 8, `skip` unread);
// `beyond` counts the values past the last edge.
std::vector<double> genea_histogram(const std::vector<GeneaSequence>& sequences, int order,
                                    const std::vector<int>& skip, const GeneaOptions& o,
                                    int64_t* beyond = nullptr);

// sqrt(1 - Σ sqrt(p q)) of the normalised histograms (0 when both are empty, 1 when one is).
double hellinger_distance(const std::vector<double>& a, const std::vector<double>& b);

// A system's figures: {"sequences", "acceleration": {mean, std}, "jerk": {mean, std},
// "velocity_histogram", "acceleration_histogram" (counts), "beyond_last_bin": {velocity,
// acceleration} (fractions of the values), "resampled" (sequences not at a multiple of 30 fps)}.
nlohmann::json genea_figures(const std::vector<GeneaSequence>& sequences,
                             const std::vector<int>& skip, const GeneaOptions& o);

}  // namespace sa::eval
