// `socialagent report --runs DIR...`: training runs side by side, the way people compare runs in
// W&B or TensorBoard: one figure with every run's training loss (solid) and validation loss
// (dashed, dots) against the step on a log scale (an inline SVG: the page works offline), and a
// table of each run's final figures (its last step, last loss and val_loss, the best val_loss
// and its step, the median samples/s, the wall time logged) beside the config keys on which the
// runs differ. A run folder is what `train` writes: metrics.jsonl (required) and config.yaml.
#pragma once

#include <string>
#include <vector>

namespace sa::exp {

struct RunsReport {
  std::string html;      // the page
  std::string markdown;  // the table, for the terminal
};

// Throws InputError naming the folder when one has no metrics.jsonl or no logged step.
RunsReport runs_report(const std::vector<std::string>& run_dirs, const std::string& title);

// Writes `out` (atomically) and returns the table as Markdown.
std::string write_runs_report(const std::string& out, const std::vector<std::string>& run_dirs,
                              const std::string& title);

}  // namespace sa::exp
