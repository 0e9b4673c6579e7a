// One system's motion metrics (eval/README.md): its 5 s clips' values and their scores against
// the real clips, for the real row and each generated folder of `evaluate`. A clip holds one or
// two people with motion; the metrics of two (FDD, DMSS) are computed on the clips that have
// both, and are "n/a" for a system that has none (Photoreal records one person per session).
#pragma once

#include <Eigen/Core>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.h"
#include "data/motion/joint_sets.h"
#include "data/motion/motion.h"
#include "eval/breakdown.h"
#include "eval/fgd.h"
#include "eval/frechet.h"

namespace sa::eval {

struct Clip {
  std::string id;     // session:start
  bool has[2] = {};   // which people have motion
  int64_t start = 0;  // the clip's first frame in its session
  // Means over the people with motion; dmss NaN unless both have it.
  double beat_align = 0, foot_skate = 0, speed = 0, accel = 0, jerk = 0, div_k = 0, dmss = NAN;
  Eigen::VectorXd kinetic[2];
  Eigen::MatrixXd speeds[2];                      // [frames - 1, J] every joint's speed, m/s
  Eigen::MatrixXd accel_norms[2], jerk_norms[2];  // eval/breakdown.h
  GaussianStats latents;                          // the FGD latents of its people
  GaussianStats distances;                        // FDD's; empty unless both have motion

  bool dyadic() const { return has[0] && has[1]; }
};

// What every clip is measured with.
struct ClipContext {
  const Config& config;
  const JointSets& js;
  const FgdExtractor& fgd;
  Eigen::Vector3d forward;  // the skeleton's facing at rest
};

// The clips of one session's (or one generated pair's) motion: eval.clip_frames frames each,
// over the frames every person with motion has. `onsets`: each person's audio onsets, seconds.
std::vector<Clip> clips_of(const std::string& id, const Motion m[2], const bool has[2],
                           const std::vector<double> onsets[2], const ClipContext& ctx);

// The real clips' statistics the systems are scored against.
struct Reference {
  GaussianStats latents, distances;
  Eigen::VectorXd kinetic_mean, kinetic_std;
};
Reference reference_of(const std::vector<Clip>& real);

// Every metric of one system: value, per-clip values (null where a clip has no value), 95%
// intervals; a metric no clip has is {"value": null, "not_applicable": why}.
nlohmann::json score(const std::vector<Clip>& clips, const Reference& ref, const Config& config,
                     const Skeleton& skeleton, const JointGroups& groups);

}  // namespace sa::eval
