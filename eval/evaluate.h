// `socialagent evaluate`: the test-split sessions of data.store, their real motion and audio
// from data.manifest, against one or more folders of `generate` outputs (one sub-folder per
// session id: person_a.bvh, person_b.bvh). Per system and per clip (eval.clip_frames,
// non-overlapping): FGD, BeatAlign, FDD, DMSS, Div_k, foot skating; values, per-clip values
// and bootstrap 95% intervals; the real test motion as a reference row.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/config.h"

namespace sa::eval {

struct Report {
  nlohmann::json metrics;  // metrics.json
  std::string markdown;    // metrics.md
};

Report evaluate(const Config& config, const std::vector<std::string>& generated_dirs);

// Writes metrics.json and metrics.md into `out_dir` (atomically).
void write_report(const std::string& out_dir, const Report& report);

}  // namespace sa::eval
