// `socialagent evaluate`: the test-split sessions of data.store, their real motion and audio
// from data.manifest, against one or more folders of `generate` outputs (one sub-folder per
// session id: person_a.bvh, person_b.bvh). Per system and per clip (eval.clip_frames,
// non-overlapping): FGD, BeatAlign, FDD, DMSS, Div_k, foot skating; values, per-clip values
// and bootstrap 95% intervals; the real test motion as a reference row.
#pragma once

#include <nlohmann/json.hpp>

#include <utility>

#include <string>
#include <vector>

#include "core/config.h"
#include "data/motion/motion.h"

namespace sa::eval {

struct Report {
  nlohmann::json metrics;  // metrics.json
  std::string markdown;    // metrics.md
};

// `length_units`: empty, one for every folder, or one per folder: m, cm, mm, inch, or auto
// (the unit whose scale makes the files' bone lengths the store's, logged). Each folder's BVH
// are read in that unit at their own frame rate, on the store's hierarchy (InputError naming
// the file and the store otherwise).
// `genea`: also GENEA's numerical evaluation (eval/genea.h) of the test files and each
// folder's, as metrics.json's "genea" and a table in metrics.md.
// `pool`: folders of one name (runs/seed0/generator, runs/seed1/generator) are samplings of one
// system: one row scores their clips together, and its "samplings" holds what each scores alone.
Report evaluate(const Config& config, const std::vector<std::string>& generated_dirs,
                const std::vector<std::string>& length_units = {}, bool genea = false,
                bool pool = false);

// Metres per unit of a length unit name (m, cm, mm, inch); InputError for anything else.
double metres_per_length_unit(const std::string& unit);

// The unit in which `skeleton`'s bones have `reference`'s lengths (given in metres): the name
// and its metres per unit, from m, cm, mm, inch, dm and ft.
std::pair<std::string, double> infer_length_unit(const Skeleton& skeleton,
                                                 const Skeleton& reference);

// Writes metrics.json and metrics.md into `out_dir` (atomically).
void write_report(const std::string& out_dir, const Report& report);

}  // namespace sa::eval
