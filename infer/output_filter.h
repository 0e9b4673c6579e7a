// The optional last step of generation (infer.output_smooth_s): a Gaussian low-pass over the
// frames of a round's decoded features, for the frame-to-frame shimmer a model leaves. Joint
// rotations are smoothed as quaternions (each frame's sign aligned with the one before, the
// mean renormalised), root positions and translations as vectors. Off by default; README
// "What users watch" has what it changes against the alternatives.
#pragma once

#include "data/feature_matrix.h"

namespace sa {

// features [K, 3J + 6 + 3T] de-normalised (data/motion/features.h); rows from `from` on are
// replaced by their smoothed values, all rows serve as context; the displacement columns are
// recomputed from the smoothed positions. sigma_frames <= 0: nothing changes.
void smooth_features(FeatureMatrix& features, int joints, int translated, double sigma_frames,
                     int from);

}  // namespace sa
