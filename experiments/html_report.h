// The quickstart's one-page HTML report: the generated conversation's video, the metrics
// table (eval/ metrics.json), the training curve, and the director's decisions per round on
// a timeline (an inline SVG: one lane per person, gaze red, imitation blue, nods green,
// moves grey, with the trigger words), plus the words of both speakers underneath.
#pragma once

#include <string>

namespace sa::exp {

struct HtmlReportInputs {
  std::string generated;       // a `generate` output folder (video.mp4, signals.json)
  std::string metrics;         // an `evaluate` metrics.json ("" = none)
  std::string training_curve;  // training_curve.png ("" = none)
  std::string transcript;      // the conversation's words ("" = none)
  std::string title = "Social Agent report";
};

// Writes `out` (atomically); media are referenced by paths relative to `out`'s folder.
void write_html_report(const std::string& out, const HtmlReportInputs& in);

}  // namespace sa::exp
