// `socialagent sweep --config experiments/NAME.yaml [--only RUN] [--report] [--fresh] [--slurm]`
#include <cstdio>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/config.h"
#include "core/errors.h"
#include "experiments/html_report.h"
#include "experiments/runs_report.h"
#include "experiments/sweep.h"

namespace sa::app {

int cmd_sweep(const Words& words) {
  Args args(
      words,
      {{"config", true, false, "the sweep file (experiments/*.yaml)"},
       {"only", true, false, "run only this run id (a Slurm array task)"},
       {"report", false, false, "only rebuild the reports from finished runs"},
       {"fresh", false, false, "delete the run folders first (the LLM cache stays)"},
       {"slurm", false, false, "write <out>/slurm.sh (one array task per run) instead of running"}},
      {}, "sweep");
  if (args.print_help("Runs an ablation sweep: one run per combination of the axes, each as child\n"
                      "processes (generate, evaluate, judge); finished runs are skipped.\n"))
    return 0;
  exp::Sweep sweep = exp::read_sweep(args.require("config"));
  exp::SweepOptions o;
  o.only = args.get("only", "");
  o.report_only = args.has("report");
  o.fresh = args.has("fresh");
  o.slurm = args.has("slurm");
  if (!o.only.empty()) {
    bool known = false;
    for (const auto& r : sweep.runs) known |= r.id == o.only;
    if (!known) throw UsageError("sweep: --only: no run '" + o.only + "' in " + sweep.file);
  }
  int failed = exp::run_sweep(sweep, o);
  if (failed)
    std::fprintf(stderr, "sweep: %d run(s) failed; re-run the same command to retry them\n",
                 failed);
  return failed ? 1 : 0;
}

int cmd_report(const Words& words) {
  Args args(words,
            {{"generated", true, false, "a generate output folder (video.mp4, signals.json)"},
             {"metrics", true, false, "an evaluate metrics.json"},
             {"curve", true, false, "a training_curve.png"},
             {"paper-table", true, false, "a sweep's paper_table.json"},
             {"transcript", true, false, "the conversation's word-level transcript"},
             {"title", true, false, "the page title"},
             {"glb", true, false, "a .glb the 3D viewer shows instead of the generated BVH pair"},
             {"runs", true, true,
              "training run folders to compare instead (their curves on one figure, their final "
              "figures and differing config keys in a table)"},
             {"out", true, false, "the HTML file to write"}},
            {}, "report");
  if (args.print_help(
          "Writes a one-page HTML report: video, director timeline, metrics, training curve; or,\n"
          "with --runs, several training runs side by side.\n"))
    return 0;
  if (args.has("runs")) {
    const std::string out = args.require("out");
    const std::string table =
        exp::write_runs_report(out, args.all("runs"), args.get("title", "Training runs"));
    std::fputs(table.c_str(), stdout);
    std::printf("report: %s\n", out.c_str());
    return 0;
  }
  exp::HtmlReportInputs in;
  in.generated = args.require("generated");
  in.metrics = args.get("metrics", "");
  in.training_curve = args.get("curve", "");
  in.paper_table = args.get("paper-table", "");
  in.transcript = args.get("transcript", "");
  in.title = args.get("title", in.title);
  in.glb = args.get("glb", "");
  const std::string out = args.require("out");
  exp::write_html_report(out, in);
  std::printf("report: %s\n", out.c_str());
  return 0;
}

}  // namespace sa::app
