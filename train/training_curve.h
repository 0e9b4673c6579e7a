// The training curve as a PNG: loss (and validation loss) against the step, log scale.
#pragma once

#include <string>
#include <vector>

namespace sa {

struct CurvePoint {
  double step;
  double value;
};

// Writes `path` (atomically); `val` may be empty.
void draw_training_curve(const std::string& path, const std::vector<CurvePoint>& loss,
                         const std::vector<CurvePoint>& val);

}  // namespace sa
