// Ablation sweeps (`socialagent sweep --config experiments/NAME.yaml`): a base config plus
// axes; every combination (times the seeds) is one run, executed as child processes of the
// `socialagent` executable itself — `generate` per test session, `evaluate`, optionally
// `direct` + `judge` — so one crash loses one run. A run is finished when its `done.json`
// exists; a run folder without it is half-finished and is redone. See experiments/README.md.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace sa::exp {

struct SweepRun {
  std::string id;                      // e.g. "infer.tau=0.8__seed=0"
  std::vector<std::string> overrides;  // key=value, applied after the sweep's `set`
  std::vector<std::pair<std::string, std::string>> axis_values;  // (axis, value) for reports
  int64_t seed = 0;
};

struct Sweep {
  std::string name, file, config, out;
  std::vector<std::string> set;
  std::vector<std::string> axes;  // axis names, in order
  std::vector<SweepRun> runs;
  bool judge = false;         // also `direct` + `judge` per session (needs an LLM backend)
  std::string judge_backend;  // overrides for the judge: agent.* settings ("" = the run's)
  std::vector<std::string> judge_set;
};

// A run's variant: its id without the seed ("all" for a sweep without axes).
std::string variant_id(const SweepRun& r);

// The runs of each variant (the same axis values, one run a seed), in the sweep's order.
std::vector<std::pair<std::string, std::vector<const SweepRun*>>> seed_variants(const Sweep& s);

// Reads a sweep file; throws InputError / ConfigError naming the file and the key.
Sweep read_sweep(const std::string& path);

struct SweepOptions {
  bool slurm = false;        // write <out>/slurm.sh (one array task per run) instead of running
  std::string only;          // run just this run id (a Slurm task)
  bool report_only = false;  // rebuild the reports from finished runs
  bool fresh = false;        // delete the run folders first (the LLM cache stays)
  std::string executable;    // the socialagent binary (default: this process)
};

// Runs (or schedules) the sweep, pools each variant's seeds (<out>/pooled/) and writes report.md,
// report.csv, plots/ and provenance.json into sweep.out; returns the number of runs that failed.
int run_sweep(const Sweep& sweep, const SweepOptions& options);

}  // namespace sa::exp
