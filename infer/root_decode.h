// The root trajectory of a generated window (infer.root_decode). The features carry the root's
// absolute position and its displacement since the previous frame (data/motion/features.h); the
// network predicts both independently, and the absolute channel, normalised by the corpus'
// whole range of positions, carries centimetres of frame-to-frame noise that the displacement
// channel (normalised by its own small std) does not. The modes:
//   position  the absolute channel as predicted;
//   velocity  the displacement integrated from an anchor: the window's first frame, or the last
//             known (inpainted) frame;
//   blend     the least-squares trajectory p minimising
//               sum_f w_f |p_f - position_f|^2 + sum_f |p_f - p_{f-1} - displacement_f|^2,
//             w_f = infer.root_blend for generated frames and 1e4 for known ones (a
//             tridiagonal system per axis, solved by the Thomas algorithm); after known frames
//             the solution's difference to the displacement integrated from the last known
//             frame eases in over `ease` frames (a smootherstep: zero value, slope and
//             curvature there), so the path leaves the known one at the displacement's
//             velocity and acceleration;
//   drift     the displacement integrated from the anchor (as velocity), plus one correction
//             per axis: the absolute channel's mean offset from that path over the window's
//             last 15 frames, eased in over all the new frames by a smootherstep from the
//             anchor. The path ends each window where the absolute channel puts it (no drift
//             over rounds) and bends to get there once a round, over seconds, where blend
//             follows the absolute channel's wiggles of a few frames.
#pragma once

#include <string>

#include "core/infer_options.h"
#include "data/motion/features.h"

namespace sa {

// Rewrites the root position columns [3J, 3J + 3) of `features` [K, 3J + 6] (de-normalised,
// metres) in place. `known`: the first frames that are given (the inpainted prefix), 0 for none.
void decode_root(FeatureMatrix& features, int joints, RootDecode mode, double blend, int known,
                 int ease = 0);

}  // namespace sa
