// A video of both people: a perspective camera at three-quarters, perpendicular to the line
// between them and far enough to frame both for the whole clip (its aim and side smoothed
// over 2 s), a floor grid with a contact mark under each person, thick bones, A orange and B
// blue with their heads marked, the top view as an inset; the two audio tracks mixed and
// muxed by ffmpeg.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>

#include "data/audio/audio_io.h"
#include "data/motion/motion.h"

namespace sa {

struct VideoOptions {
  int width = 1280, height = 720;
  AudioTrack audio_a, audio_b;  // mixed into the sound track when given
  // The head's facing in its own frame that the nose and the gaze ray are drawn along (the
  // generator's head axis, data/motion/head_axis.h); unset: the body's rest forward.
  std::optional<Eigen::Vector3d> head_axis;
};

// Writes `path` (an .mp4) atomically; throws InputError when ffmpeg fails or is missing.
void render_dyad_video(const std::string& path, const Motion& a, const Motion& b,
                       const VideoOptions& o);

}  // namespace sa
