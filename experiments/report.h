// A sweep's reports from its finished runs (<out>/runs/<id>/done.json):
//   report.csv      one row per run: the axis values, the seed, each metric's value and 95%
//                   interval (and the judge's scores); numbers as %.6g, nothing run-specific
//                   (no times, no paths), so a re-run that gives the same numbers gives the
//                   same bytes;
//   report.md       the same as tables laid out like the paper's (system x metrics, mean
//                   [95% interval]), then the provenance of every run;
//   plots/metrics.png  each metric against the runs (error bars: the intervals), lines when
//                   the sweep has one numeric axis;
//   provenance.json config hash, git commit, seed, checkpoint hash, LLM backend, calls and
//                   cache hits of every run.
#pragma once

#include "experiments/sweep.h"

namespace sa::exp {

void write_reports(const Sweep& sweep);

}  // namespace sa::exp
