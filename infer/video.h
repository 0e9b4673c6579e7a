// A video of both people as skeletons, a front and a top view side by side, with the two
// audio tracks mixed and muxed by ffmpeg.
#pragma once

#include <string>

#include "data/motion.h"

namespace sa {

struct VideoOptions {
  int width = 1280, height = 540;  // both panels together
  std::string audio_a, audio_b;    // mixed into the sound track when given
};

// Writes `path` (an .mp4) atomically; throws InputError when ffmpeg fails or is missing.
void render_dyad_video(const std::string& path, const Motion& a, const Motion& b,
                       const VideoOptions& o);

}  // namespace sa
