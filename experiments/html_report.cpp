#include "experiments/html_report.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/base64.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"
#include "core/log.h"
#include "data/motion/bvh.h"
#include "eval/metric_names.h"
#include "experiments/html_tables.h"
#include "experiments/viewer_assets.h"
#include "experiments/viewer_motion.h"
#include "scene/conversation.h"

#ifndef SA_SOURCE_DIR
#define SA_SOURCE_DIR "."
#endif

namespace sa::exp {
namespace {

namespace fs = std::filesystem;

std::string esc(const std::string& s) { return html_escape(s); }

std::string relative(const std::string& path, const std::string& out) {
  return fs::relative(fs::absolute(path), fs::absolute(out).parent_path()).string();
}

std::string metrics_table(const nlohmann::json& m) {
  std::string h = "<table><tr><th>system</th><th>clips</th>";
  for (const eval::MetricName& k : eval::kMotionMetrics) h += "<th>" + esc(k.title) + "</th>";
  h += "</tr>";
  for (const auto& s : m["systems"]) {
    h += fmt::format("<tr><td>{}</td><td>{}</td>", esc(s["name"].get<std::string>()),
                     s["clips"].get<int>());
    for (const eval::MetricName& k : eval::kMotionMetrics) {
      const auto& v = s[k.key];
      if (!v.contains("value") || !v["value"].is_number()) {
        h += v.contains("not_applicable")
                 ? "<td title=\"" + esc(v["not_applicable"].get<std::string>()) + "\">n/a</td>"
                 : std::string("<td>–</td>");
        continue;
      }
      h += "<td>" + eval::metric_number(v["value"].get<double>());
      if (v["ci95"].is_array())
        h += "<br><small>[" + eval::metric_number(v["ci95"][0].get<double>()) + ", " +
             eval::metric_number(v["ci95"][1].get<double>()) + "]</small>";
      h += "</td>";
      if (v.contains("ratio_to_real") && v["ratio_to_real"].is_number())
        h.insert(h.size() - 5,
                 fmt::format("<br><small>{:.2f}× real</small>", v["ratio_to_real"].get<double>()));
      if (v.contains("split_half") && v["split_half"].is_number())
        h.insert(h.size() - 5, fmt::format("<br><small>split-half {:.3f}</small>",
                                           v["split_half"].get<double>()));
    }
    h += "</tr>";
  }
  h += "</table><p class=note>Means with bootstrap 95% intervals over 5 s clips; the <i>real</i> "
       "row is the test split itself, so its FGD and FDD are 0 without an interval; its "
       "<i>split-half</i> figure (even clips against odd clips) is what two real samples score. "
       "Parameters: ";
  for (const auto& [k, v] : m["parameters"].items())
    h += fmt::format("<code>{}={}</code> ", esc(k), esc(v.dump()));
  return h + "</p>";
}

// Where the jerk sits (per joint group, the hop-phase peak) and the director's constraint
// errors, from the same metrics.json (eval/README.md "Breakdowns", "Constraint errors").
std::string breakdown_tables(const nlohmann::json& m) {
  auto num = [](const nlohmann::json& v, const char* f) {
    return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : std::string("–");
  };
  const char* groups[] = {"torso_head", "arms", "hands", "legs_feet"};
  std::string h =
      "<table><tr><th>system</th><th>jerk torso/head</th><th>arms</th><th>hands</th>"
      "<th>legs/feet</th><th>hop-phase peak / median</th><th>join / median</th></tr>";
  for (const auto& s : m["systems"]) {
    if (!s.contains("kinematics")) continue;
    const auto& k = s["kinematics"];
    h += "<tr><td>" + esc(s["name"].get<std::string>()) + "</td>";
    for (const char* g : groups) {
      if (!k["by_group"].contains(g)) {
        h += "<td>–</td>";
        continue;
      }
      const auto& v = k["by_group"][g];
      h += "<td>" + num(v["jerk"], "{:.1f}");
      if (v.contains("jerk_ratio_to_real"))
        h += "<br><small>" + num(v["jerk_ratio_to_real"], "{:.2f}") + "× real</small>";
      h += "</td>";
    }
    h += k.contains("jerk_by_phase")
             ? fmt::format("<td>{} <small>(phase {})</small></td><td>{}</td>",
                           num(k["jerk_by_phase"]["max_over_median"], "{:.2f}"),
                           k["jerk_by_phase"]["max_phase"].get<int>(),
                           num(k["jerk_by_phase"]["boundary_over_median"], "{:.2f}"))
             : std::string("<td>–</td><td>–</td>");
    h += "</tr>";
  }
  h += "</table><p class=note>Mean jerk (m/s³) per joint group; the hop-phase peak is the "
       "largest mean jerk at one frame position within the generation hop over the median "
       "position; the join's is the largest of the phases spanning a round's join (the last two "
       "and the first) over the median (the data's own peaks, a walk's steps, can sit at any "
       "phase).</p>";
  h += "<table><tr><th>system</th><th>speed torso/head</th><th>arms</th><th>hands</th>"
       "<th>legs/feet</th><th>accel torso/head</th><th>arms</th><th>hands</th>"
       "<th>legs/feet</th></tr>";
  for (const auto& s : m["systems"]) {
    if (!s.contains("kinematics")) continue;
    const auto& k = s["kinematics"];
    h += "<tr><td>" + esc(s["name"].get<std::string>()) + "</td>";
    for (const char* q : {"speed", "accel"}) {
      for (const char* g : groups) {
        if (!k["by_group"].contains(g) || !k["by_group"][g].contains(q)) {
          h += "<td>–</td>";
          continue;
        }
        const auto& v = k["by_group"][g];
        const std::string r = std::string(q) + "_ratio_to_real";
        h += "<td>" + num(v[q], "{:.3f}");
        if (v.contains(r)) h += "<br><small>" + num(v[r], "{:.2f}") + "× real</small>";
        h += "</td>";
      }
    }
    h += "</tr>";
  }
  h += "</table><p class=note>Mean joint speed (m/s) and acceleration (m/s²) per joint group: "
       "damped motion is slower than real; shimmer adds acceleration and jerk, not speed.</p>";
  bool any = false;
  for (const auto& s : m["systems"]) any = any || s.contains("constraints");
  if (!any) return h;
  h += "<table><tr><th>system</th><th>gaze frames</th><th>gaze angle °</th><th>moves</th>"
       "<th>root error m</th><th>facing error °</th><th>targets from</th></tr>";
  for (const auto& s : m["systems"]) {
    if (!s.contains("constraints")) continue;
    const auto& c = s["constraints"];
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        esc(s["name"].get<std::string>()), c["gaze"]["frames"].get<int64_t>(),
        num(c["gaze"]["angle_deg"], "{:.1f}"), c["root"]["moves"].get<int>(),
        num(c["root"]["position_error_m"], "{:.3f}"), num(c["root"]["yaw_error_deg"], "{:.1f}"),
        esc(c["targets_from"].get<std::string>()));
  }
  return h +
         "</table><p class=note>Gaze angle: on the frames the director asked a person to "
         "look at the partner, the horizontal angle between the head's facing and the "
         "partner's head. A system without targets of its own is scored on another's.</p>";
}

// Word labels that would overlap the previous one in their row go to the next row (two per
// speaker); a word with no free row keeps its bar and shows its text on hover only.
std::string timeline(const nlohmann::json& signals, const nlohmann::json& words) {
  double duration = 1;
  for (const auto& r : signals.value("rounds", nlohmann::json::array()))
    duration = std::max(duration, r["new_frames"][1].get<double>() / 30.0);
  for (const auto& w : words) duration = std::max(duration, w["end"].get<double>());
  const double px = 40, x0 = 70;  // pixels per second, the time axis' origin
  const double char_px = 6.4;     // an 11 px sans-serif character, a little generously
  const int lane = 46, lanes_h = 4 * lane;
  const int W = static_cast<int>(duration * px + x0 + 10);
  std::string svg = fmt::format(
      "<svg id='timeline' width='{}' height='{}' xmlns='http://www.w3.org/2000/svg' "
      "font-size='11'>",
      W, lanes_h + 30);
  auto x = [&](double t) { return x0 + t * px; };
  for (int s = 0; s <= static_cast<int>(duration); ++s)
    svg += fmt::format(
        "<line x1='{0}' y1='0' x2='{0}' y2='{1}' stroke='#eee'/><text x='{0}' y='{2}' "
        "fill='#999'>{3}s</text>",
        x(s), lanes_h + 10, lanes_h + 24, s);
  for (const auto& r : signals.value("rounds", nlohmann::json::array())) {
    double t = r["new_frames"][0].get<double>() / 30.0;
    svg += fmt::format(
        "<line x1='{0}' y1='0' x2='{0}' y2='{1}' stroke='#ccc' stroke-dasharray='3,3'/>", x(t),
        lanes_h);
  }
  const char* lanes[] = {"A words", "A acts", "B acts", "B words"};
  for (int l = 0; l < 4; ++l)
    svg += fmt::format("<text x='4' y='{}' fill='#333'>{}</text>", l * lane + 26, lanes[l]);
  double row_end[2][2] = {{-1e9, -1e9}, {-1e9, -1e9}};  // [speaker][row]: where the last label ends
  for (const auto& w : words) {
    const int who = w["speaker"] == "a" ? 0 : 1, l = who ? 3 : 0;
    const double a = w["start"].get<double>(), b = w["end"].get<double>();
    const std::string text = w["word"].get<std::string>();
    const double label = x(a) + 1, label_end = label + char_px * text.size() + 3;
    int row = label >= row_end[who][0] ? 0 : label >= row_end[who][1] ? 1 : -1;
    svg += fmt::format(
        "<g class='word' data-t='{:.3f}'><title>{} {:.2f}–{:.2f} s: {}</title>"
        "<rect x='{}' y='{}' width='{}' height='30' fill='#dde8f5'/>",
        a, who ? "B" : "A", a, b, esc(text), x(a), l * lane + 6, std::max(1.0, (b - a) * px));
    if (row >= 0) {
      row_end[who][row] = label_end;
      svg +=
          fmt::format("<text x='{}' y='{}'>{}</text>", label, l * lane + 18 + 14 * row, esc(text));
    }
    svg += "</g>";
  }
  const std::map<std::string, std::string> colour = {
      {"gaze", "#d9534f"}, {"imitate", "#337ab7"}, {"nod", "#5cb85c"}, {"move", "#888"}};
  int stack[2] = {0, 0};
  for (const auto& s : signals.value("signals", nlohmann::json::array())) {
    const std::string type = s["type"];
    int l = s["person"] == "a" ? 1 : 2, p = l - 1;
    double a = s["start_s"].get<double>(), d = s.value("duration_s", 2.5);
    int dy = (stack[p]++ % 3) * 10;
    svg += fmt::format(
        "<rect class='signal' data-t='{:.3f}' x='{}' y='{}' width='{}' height='9' rx='3' "
        "fill='{}' opacity='0.85'><title>{} {} at {:.2f} s (click to jump)</title></rect>",
        a, x(a), l * lane + 8 + dy, std::max(3.0, d * px),
        colour.count(type) ? colour.at(type) : "#000", type, s["person"].get<std::string>(), a);
  }
  svg += fmt::format(
      "<line id='timeline-cursor' data-px='{}' data-x0='{}' x1='{}' y1='0' x2='{}' y2='{}' "
      "stroke='#111' stroke-width='1.5'/>",
      px, x0, x0, x0, lanes_h);
  return svg + "</svg>";
}

std::string decisions_table(const nlohmann::json& signals) {
  std::string h =
      "<table><tr><th>round</th><th>new frames "
      "(s)</th><th>states</th><th>signals</th><th>why</th></tr>";
  for (const auto& r : signals.value("rounds", nlohmann::json::array())) {
    std::string sig, why;
    for (const auto& s : r.value("signals", nlohmann::json::array()))
      sig += fmt::format("{} {} @ {:.2f}<br>", s["type"].get<std::string>(),
                         s["person"].get<std::string>(), s["start_s"].get<double>());
    const auto& agent = r.value("agent", nlohmann::json::object());
    for (const auto& n : agent.value("rules", nlohmann::json::array()))
      why += esc(n.value("rule", "")) +
             (n.contains("word") ? " ('" + esc(n["word"].get<std::string>()) + "')" : "") + "<br>";
    if (agent.contains("decision")) why += esc(agent["decision"].dump()).substr(0, 300);
    h += fmt::format("<tr><td>{}</td><td>{:.1f}–{:.1f}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                     r["round"].get<int>(), r["new_frames"][0].get<double>() / 30,
                     r["new_frames"][1].get<double>() / 30, esc(r["state"].dump()),
                     sig.empty() ? "—" : sig, why.empty() ? "—" : why);
  }
  return h + "</table>";
}

// Sets the video's source from its data-src once; without a viewer, at the load event.
constexpr const char* kLoadVideo =
    "<script>window.loadVideo = function () { const v = document.getElementById('video'); "
    "if (v && v.dataset.src && !v.getAttribute('src')) v.src = v.dataset.src; };"
    "if (!document.getElementById('view3d')) window.addEventListener('load', loadVideo);"
    "</script>";

// The 3D viewer: a canvas, its controls, three.js and the viewer script, the two people's motion.
// Returns "" and sets `why` when it cannot be made.
std::string viewer(const HtmlReportInputs& in, const std::optional<Eigen::Vector3d>& head_axis,
                   std::string& why) {
  const std::string scripts =
      viewer_scripts(viewer_dir(in.viewer_dir), {"people.js", "viewer.js"}, why);
  if (scripts.empty()) return "";
  if (in.glb.empty()) {
    for (int p = 0; p < 2; ++p) {
      if (!fs::is_regular_file(conversation_bvh_path(in.generated, p))) {
        why = conversation_bvh_path(in.generated, p) + " is missing";
        return "";
      }
    }
  }
  const std::string glb_name = esc(fs::path(in.glb).filename().string());
  std::string h = fmt::format(
      "<h2>The motion in 3D</h2><div id='viewer'><canvas id='view3d' width='960' "
      "height='540'></canvas><div class='controls'><button id='viewer-play'>play</button> "
      "<input id='viewer-scrub' type='range' min='0' max='1' step='0.01' value='0'> "
      "<span id='viewer-time'></span> <label><input id='viewer-gaze' type='checkbox' checked> "
      "gaze rays</label> · <label>open a .glb: <input id='viewer-glb' type='file' "
      "accept='.glb,.gltf'></label></div><p id='viewer-status' class=note>Drag to orbit, "
      "scroll to zoom; the video's speech is the clock. Person A orange, person B blue; each "
      "head's nose and gaze ray point where it faces. {}Viewer: three.js {} (MIT), inlined.</p>"
      "</div>",
      in.glb.empty() ? "" : "Showing " + glb_name + ". ", kThreeVersion);
  if (!in.glb.empty()) {
    // The .glb itself, base64 (the viewer reads it with GLTFLoader, as any glTF file).
    if (!fs::is_regular_file(in.glb))
      throw InputError("report: --glb " + in.glb + ": no such file");
    h += fmt::format("<script type='application/octet-stream' id='motion-glb' data-name='{}'>",
                     glb_name) +
         base64(read_file(in.glb)) + "</script>";
  } else {
    // The motion as rotations ready to draw (experiments/viewer_motion.h), not BVH text:
    // parsing two 2-minute BVH files in the browser took 2.9 s of the viewer's 4.2 s to its
    // first frame.
    for (int p = 0; p < 2; ++p) {
      const std::string bvh = conversation_bvh_path(in.generated, p);
      try {
        h += fmt::format("<script type='application/json' id='motion-{}'>", p ? "b" : "a") +
             inline_safe(viewer_motion(bvh_to_motion(read_bvh(bvh)), head_axis).dump()) +
             "</script>";
      } catch (const InputError& e) {
        why = e.what();
        return "";
      }
    }
  }
  return h + scripts;
}

}  // namespace

void write_html_report(const std::string& out, const HtmlReportInputs& in) {
  const nlohmann::json signals = read_json_file(conversation_signals_path(in.generated));
  const nlohmann::json words =
      in.transcript.empty() ? nlohmann::json::array() : read_json_file(in.transcript);
  std::string h =
      "<!doctype html><html><head><meta charset='utf-8'><title>" + esc(in.title) +
      "</title><style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px "
      "8px;font-size:13px;vertical-align:top}"
      ".note{color:#666;font-size:12px}.scroll{overflow-x:auto;border:1px solid "
      "#eee}#view3d{width:100%;max-width:960px;border:1px solid #ddd}#viewer-scrub{width:60%}"
      "#timeline [data-t]{cursor:pointer}</style></head><body>";
  h += "<h1>" + esc(in.title) + "</h1>";
  const auto& agent = signals.value("agent", nlohmann::json::object());
  const auto& layout = signals.value("layout", nlohmann::json::object());
  h += fmt::format(
      "<p>Director: <b>{}</b>{}. Layout: θ = {:.0f}°, φ = {:.0f}°, d = {:.2f} m{}.</p>",
      esc(agent.value("backend", "none")),
      agent.contains("model") ? ", model " + esc(agent["model"].get<std::string>()) : "",
      layout.value("theta_deg", 0.0), layout.value("phi_deg", 0.0), layout.value("distance_m", 1.0),
      signals.contains("scene") ? ", " + esc(signals["scene"]["context"].value("closeness", "")) +
                                      " scene, " + esc(signals["scene"].value("formation", ""))
                                : "");
  if (fs::is_regular_file(in.generated + "/video.mp4")) {
    // The source is set by window.loadVideo, once the viewer has drawn (viewer.js) or, without
    // a viewer, at the page's load event.
    h += "<h2>The conversation</h2><video id='video' controls width='100%' preload='metadata' "
         "data-src='" +
         esc(relative(in.generated + "/video.mp4", out)) +
         "'></video><p class=note>A three-quarter view of both people with the top view inset; "
         "the two speech tracks mixed.</p>";
  }
  // The viewer's canvas under the video, its scripts at the end (they wire up the timeline).
  std::string why, scripts,
      view = viewer(in, steered_head_axis(signals, conversation_signals_path(in.generated)), why);
  if (view.empty()) {
    log::warn("report: no 3D viewer: {}", why);
    h += "<p class=note>No 3D viewer: " + esc(why) + ".</p>";
  } else {
    scripts = view.substr(view.find("<script"));
    h += view.substr(0, view.find("<script"));
  }
  h += "<h2>The director's decisions</h2><p class=note>Rounds (dashed) of 2.5 s; gaze red, "
       "imitation blue, nod green, "
       "move grey; hover a bar for its time.</p><div class=scroll>" +
       timeline(signals, words) + "</div>" + decisions_table(signals);
  if (!in.metrics.empty()) {
    const nlohmann::json m = read_json_file(in.metrics);
    h += "<h2>Metrics</h2>" + metrics_table(m) + breakdown_tables(m) + session_table_html(m) +
         interaction_table_html(m);
  }
  if (!in.paper_table.empty()) {
    h += "<h2>The paper's comparison</h2>" + paper_table_html(read_json_file(in.paper_table));
  }
  if (!in.training_curve.empty() && fs::is_regular_file(in.training_curve))
    h += "<h2>Training</h2><img src='" + esc(relative(in.training_curve, out)) + "' width='640'>";
  h += "<p class=note>Outputs: <code>" + esc(in.generated) +
       "</code> (person_a.bvh, person_b.bvh, signals.json).</p>" + kLoadVideo + scripts +
       "</body></html>\n";
  write_file_atomic(out, h);
}

}  // namespace sa::exp
