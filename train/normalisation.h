// The feature normalisation the model trains and samples in (train.normalisation). The store
// holds per-dimension statistics over the train split; over a mixed corpus (sitting and
// standing) a joint's per-dimension std mixes poses, and dimensions that are (near) constant
// get a std of 1e-4, so a thousandth of a radian there is ten stds. The modes:
//   dim    the store's per-dimension std as it is;
//   group  one std per joint (the RMS of its three rotation channels); root channels as dim;
//   floor  per dimension, floored at std_floor x the mean std of its group (all rotation
//          channels; the root position; the root displacement).
// The checkpoint stores the std it was trained with; generation reads it from there.
#pragma once

#include <string>
#include <vector>

namespace sa {

// raw_std: [D = 3J + 6] the store's per-dimension std -> the std to normalise with.
std::vector<float> normalisation_std(const std::vector<float>& raw_std, const std::string& mode,
                                     double floor);

}  // namespace sa
