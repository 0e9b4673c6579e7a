// What a sweep's run keeps of its evaluation and judging (<out>/runs/<id>/done.json, and
// <out>/pooled/<variant>/done.json): each metric's value, interval and ratio to real, without
// the per-clip values.
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/sweep.h"

namespace sa::exp {

// done.json's figures from the run's metrics.json: the system's and the real rows' summaries.
nlohmann::json run_summary(const SweepRun& r, const nlohmann::json& metrics);

// The judge's mean scores over a run's directions (judge.json).
nlohmann::json judge_summary(const nlohmann::json& jj);

}  // namespace sa::exp
