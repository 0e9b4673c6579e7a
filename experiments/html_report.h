// The quickstart's one-page HTML report: the generated conversation's video, an interactive
// 3D viewer of both people's BVH or of a .glb (three.js r147 and its GLTFLoader, inlined so the
// page works offline from file:// and when moved; experiments/viewer/), the metrics table (eval/
// metrics.json), the training curve, and the director's decisions per round on a timeline (an
// inline SVG: one lane per person, gaze red, imitation blue, nods green, moves grey; the words of
// both speakers in lanes of their own, thinned or stacked so that no label overlaps another, the
// full text on hover). A cursor follows the playback; clicking a signal or word jumps there.
#pragma once

#include <string>

namespace sa::exp {

struct HtmlReportInputs {
  std::string generated;       // a `generate` output folder (video.mp4, signals.json)
  std::string metrics;         // an `evaluate` metrics.json ("" = none)
  std::string training_curve;  // training_curve.png ("" = none)
  std::string paper_table;     // a sweep's paper_table.json ("" = none)
  std::string transcript;      // the conversation's words ("" = none)
  std::string title = "Social Agent report";
  // A .glb (`generate --glb`, `socialagent export`) the viewer shows instead of the generated
  // BVH pair ("" = the BVH pair), inlined.
  std::string glb;
  // The viewer's assets (viewer.js, node_modules/three): "" = $SA_VIEWER_DIR, else the source
  // tree's experiments/viewer. Missing: the report has no viewer and says why.
  std::string viewer_dir;
};

// The three.js version the viewer inlines (experiments/viewer/package.json).
constexpr const char* kThreeVersion = "0.147.0";

// Writes `out` (atomically); media are referenced by paths relative to `out`'s folder.
void write_html_report(const std::string& out, const HtmlReportInputs& in);

}  // namespace sa::exp
