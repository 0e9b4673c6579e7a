// Pictures for vision-capable modules: both people's pose at one frame as stick figures (a
// front view and a top view, A blue, B orange) for the Visual Motion Descriptor, and a layout
// drawn from above (positions and facing arrows) for the LLM judge. PNG bytes.
#pragma once

#include <string>

#include "data/motion/motion.h"
#include "scene/world.h"

namespace sa::agent {

std::string render_pose_png(const Motion& a, const Motion& b, int frame, int width = 768,
                            int height = 384);
std::string render_layout_png(const TopView& a, const TopView& b, int size = 384);

}  // namespace sa::agent
