#include "eval/metrics_markdown.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <initializer_list>

#include "eval/breakdown.h"
#include "eval/genea.h"
#include "eval/interaction.h"
#include "eval/metric_names.h"

namespace sa::eval {
namespace {

std::string number_or_dash(const nlohmann::json& v, const char* f) {
  return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : std::string("–");
}

// A value with its "× real" in brackets when `ratio` is a number, "(real still)" when it is
// null beside a moving value (breakdown.h, kStill).
std::string with_ratio(const nlohmann::json& v, const nlohmann::json& ratio, const char* f) {
  std::string c = number_or_dash(v, f);
  if (ratio.is_number())
    c += " (" + number_or_dash(ratio, "{:.2f}") + "×)";
  else if (ratio.is_null() && v.is_number() && v.get<double>() >= kStill)
    c += " (real still)";
  return c;
}

// One row per system of its by_group figures `quantities`, each over the four groups, with
// "× real" in brackets where it has a ratio.
std::string group_rows(const nlohmann::json& metrics,
                       std::initializer_list<const char*> quantities) {
  std::string md;
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("kinematics")) continue;
    const auto& k = s["kinematics"];
    md += "| " + s["name"].get<std::string>() + " |";
    for (const char* q : quantities) {
      for (const char* g : {"torso_head", "arms", "hands", "legs_feet"}) {
        if (!k["by_group"].contains(g) || !k["by_group"][g].contains(q)) {
          md += " – |";
          continue;
        }
        const auto& v = k["by_group"][g];
        md += " " + number_or_dash(v[q], "{:.3f}");
        const std::string r = std::string(q) + "_ratio_to_real";
        if (v.contains(r)) md += " (" + number_or_dash(v[r], "{:.2f}") + "×)";
        md += " |";
      }
    }
    md += "\n";
  }
  return md;
}

// The hands' gesture peaks (eval/gesture_peaks.h): how often a hand rises, how far, how fast.
std::string peaks_markdown(const nlohmann::json& metrics) {
  std::string md;
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("gesture_peaks")) continue;
    const auto& g = s["gesture_peaks"];
    auto cell = [&](const char* k, const char* f) {  // the real row has no ratios
      const std::string key = std::string(k) + "_ratio_to_real";
      return g.contains(key) ? with_ratio(g[k], g[key], f) : number_or_dash(g[k], f);
    };
    if (md.empty())
      md = fmt::format(
          "\nThe hands' gesture peaks: a hand's height over the root, less its 20th "
          "percentile, where it is the largest within 0.5 s either side and above 2 cm "
          "(eval/README.md). Full: reaching {:.3f} m, 0.8× the real median; a stroke made "
          "half-way counts as a peak but not as a full one. × real in brackets.\n\n| system | "
          "peaks a minute | full a minute | amplitude p25 / p50 / p75 (m) | peak speed p50 "
          "(m/s) |\n| --- | --- | --- | --- | --- |\n",
          g["full_threshold"].get<double>());
    md += fmt::format("| {} | {} | {} | {} / {} / {} | {} |\n", s["name"].get<std::string>(),
                      cell("per_minute", "{:.1f}"), cell("full_per_minute", "{:.1f}"),
                      number_or_dash(g["amplitude_p25"], "{:.3f}"), cell("amplitude_p50", "{:.3f}"),
                      number_or_dash(g["amplitude_p75"], "{:.3f}"), cell("speed_p50", "{:.2f}"));
  }
  return md;
}

// Per test session (the real row's order): each system's speed, acceleration and jerk against
// that session's real motion, and its jerk per joint group.
std::string session_markdown(const nlohmann::json& metrics) {
  const std::vector<SessionRow> rows = session_rows(metrics);
  if (rows.empty()) return "";
  std::string md =
      "\n## Kinematics by session\n\nEach test session's mean joint speed (m/s), acceleration "
      "(m/s²) and jerk (m/s³), and its jerk per joint group, × the same session's real motion in "
      "brackets. The pooled figures above are the moving sessions' (a walk's jerk is ten times "
      "a seated talk's): a still session's jitter shows here.\n\n| session | system | person "
      "clips | speed | accel | jerk | jerk torso_head | arms | hands | legs_feet |\n| --- | --- | "
      "--- | --- | --- | --- | --- | --- | --- | --- |\n";
  // The real row has no ratios: "" prints nothing.
  auto r = [](const nlohmann::json& v, const std::string& k) {
    return v.contains(k + "_ratio_to_real") ? v[k + "_ratio_to_real"] : nlohmann::json("");
  };
  for (const SessionRow& row : rows) {
    const auto& v = *row.figures;
    md += fmt::format("| {} | {} | {} | {} | {} | {} |", row.session, row.system,
                      v["person_clips"].get<int>(), with_ratio(v["speed"], r(v, "speed"), "{:.3f}"),
                      with_ratio(v["accel"], r(v, "accel"), "{:.3f}"),
                      with_ratio(v["jerk"], r(v, "jerk"), "{:.2f}"));
    for (const char* g : {"torso_head", "arms", "hands", "legs_feet"})
      md += v["by_group"].contains(g)
                ? " " +
                      with_ratio(v["by_group"][g]["jerk"], r(v["by_group"][g], "jerk"), "{:.2f}") +
                      " |"
                : std::string(" – |");
    md += "\n";
  }
  std::string worst;
  for (const auto& s : metrics["systems"])
    if (s.contains("kinematics") && s["kinematics"].contains("by_session_jerk_ratio_max") &&
        s["kinematics"]["by_session_jerk_ratio_max"].is_object())
      worst +=
          fmt::format("{}{} {:.2f}× ({})", worst.empty() ? "" : ", ", s["name"].get<std::string>(),
                      s["kinematics"]["by_session_jerk_ratio_max"]["value"].get<double>(),
                      s["kinematics"]["by_session_jerk_ratio_max"]["session"].get<std::string>());
  if (!worst.empty()) md += "\nThe largest session jerk × real: " + worst + ".\n";
  // The strokes by session: a pooled percentile mixes a session that gestures often with one
  // that gestures seldom.
  md +=
      "\nThe hands' speed per session (m/s): the mean and the 90th and 95th percentiles over "
      "every frame and hand joint, × the same session's real motion in brackets.\n\n| session | "
      "system | hands speed | p90 | p95 |\n| --- | --- | --- | --- | --- |\n";
  for (const SessionRow& row : rows) {
    const auto& v = *row.figures;
    if (!v["by_group"].contains("hands")) continue;
    const auto& h = v["by_group"]["hands"];
    md += fmt::format("| {} | {} | {} | {} | {} |\n", row.session, row.system,
                      with_ratio(h["speed"], r(h, "speed"), "{:.3f}"),
                      with_ratio(h["speed_p90"], r(h, "speed_p90"), "{:.3f}"),
                      with_ratio(h["speed_p95"], r(h, "speed_p95"), "{:.3f}"));
  }
  md += peaks_markdown(metrics);
  return md;
}

// The joint-group, hop-phase and constraint tables.
std::string breakdown_markdown(const nlohmann::json& metrics) {
  auto num = [](const nlohmann::json& v, const char* f) {
    return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : std::string("–");
  };
  std::string md =
      "## Kinematics by joint group\n\nMean jerk (m/s³) per group, × real in brackets; the "
      "jerk by phase within the generation hop (frame modulo infer.hop): its largest phase "
      "over its median, and the round join's phases (the last two and the first) over it.\n\n"
      "| system | torso_head | arms | hands | legs_feet | hop phase max / median | join / "
      "median |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("kinematics")) continue;
    const auto& k = s["kinematics"];
    md += "| " + s["name"].get<std::string>() + " |";
    for (const char* g : {"torso_head", "arms", "hands", "legs_feet"}) {
      if (!k["by_group"].contains(g)) {
        md += " – |";
        continue;
      }
      const auto& v = k["by_group"][g];
      md += " " + num(v["jerk"], "{:.1f}");
      if (v.contains("jerk_ratio_to_real"))
        md += " (" + num(v["jerk_ratio_to_real"], "{:.2f}") + "×)";
      md += " |";
    }
    if (k.contains("jerk_by_phase")) {
      const auto& ph = k["jerk_by_phase"];
      md += fmt::format(" {} at phase {} | {} |", num(ph["max_over_median"], "{:.2f}"),
                        ph["max_phase"].get<int>(), num(ph["boundary_over_median"], "{:.2f}"));
    } else {
      md += " – | – |";
    }
    md += "\n";
  }
  md +=
      "\nMean joint speed and acceleration per group (m/s, m/s²), × real in brackets: damped "
      "motion is slow, shimmer adds acceleration and jerk without speed.\n\n| system | speed "
      "torso_head | arms | hands | legs_feet | accel torso_head | arms | hands | legs_feet |\n| "
      "--- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  md += group_rows(metrics, {"speed", "accel"});
  md +=
      "\nJoint speed's 90th and 95th percentiles per group (m/s, every frame and joint), × real "
      "in brackets: a gesture's strokes, which the mean hides.\n\n| system | p90 torso_head | "
      "arms | hands | legs_feet | p95 torso_head | arms | hands | legs_feet |\n| --- | --- | --- "
      "| --- | --- | --- | --- | --- | --- |\n";
  md += group_rows(metrics, {"speed_p90", "speed_p95"});
  md += session_markdown(metrics);
  bool any = false;
  for (const auto& s : metrics["systems"]) any = any || s.contains("constraints");
  if (!any) return md + "\n";
  md +=
      "\n## Constraint errors\n\nOn the frames the director asked a person to look at the "
      "partner, the horizontal angle between the head's facing and the partner's head; where "
      "a move was asked to end, the root's distance and facing error. A system without "
      "targets of its own is scored on another's (`targets from`).\n\n| system | gaze frames "
      "| gaze angle ° (A, B) | moves | root error m | facing error ° | targets from |\n| --- "
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("constraints")) continue;
    const auto& c = s["constraints"];
    md += fmt::format(
        "| {} | {} | {} ({}, {}) | {} | {} | {} | {} |\n", s["name"].get<std::string>(),
        c["gaze"]["frames"].get<int64_t>(), num(c["gaze"]["angle_deg"], "{:.1f}"),
        num(c["gaze"]["angle_deg_a"], "{:.1f}"), num(c["gaze"]["angle_deg_b"], "{:.1f}"),
        c["root"]["moves"].get<int>(), num(c["root"]["position_error_m"], "{:.3f}"),
        num(c["root"]["yaw_error_deg"], "{:.1f}"), c["targets_from"].get<std::string>());
  }
  return md + "\n";
}

// A system's Hellinger distance `key` (hellinger_velocity, hellinger_moving_acceleration, ...)
// to three places; the real row's, 0 with its split-half (split_half_<key>) beside it.
std::string hellinger_cell(const nlohmann::json& s, const std::string& key) {
  const std::string split = "split_half_" + key;
  if (s.contains(split))
    return s[split].is_number() ? fmt::format("0 (split-half {:.3f})", s[split].get<double>())
                                : std::string("0");
  const auto& v = s[key];
  return v.is_number() ? fmt::format("{:.3f}", v.get<double>()) : std::string("–");
}

// The Hellinger distances of the main table broken down: each system's share of joint-frames
// in the histograms' first bin (a joint at rest) and the distance of the moving rest.
std::string hellinger_breakdown_markdown(const nlohmann::json& metrics) {
  if (!metrics.contains("genea")) return "";
  const auto& g = metrics["genea"];
  const double width = g["parameters"]["bin_width"].get<double>();
  std::string md = fmt::format(
      "### Where the Hellinger distances come from\n\nThe share of joint-frames in GENEA's first "
      "bin (under {} cm/s, cm/s²: a joint at rest) and the distances of the rest, the moving "
      "joints' histograms (the real row: its split-half). A synthetic corpus holds joints "
      "exactly still, which no sampled motion does: there the first bin alone parts the "
      "systems from the real motion.\n\n| system | at rest: velocity | acceleration | "
      "Hellinger velocity, moving ↓ | acceleration, moving ↓ |\n| --- | --- | --- | --- | --- "
      "|\n",
      width);
  auto share = [](const nlohmann::json& s, const std::string& h) {
    const auto& v = s["first_bin_share_" + h];
    return v.is_number() ? fmt::format("{:.1f}%", 100 * v.get<double>()) : std::string("–");
  };
  for (const auto& s : g["systems"])
    md += fmt::format("| {} | {} | {} | {} | {} |\n", s["name"].get<std::string>(),
                      share(s, "velocity"), share(s, "acceleration"),
                      hellinger_cell(s, "hellinger_moving_velocity"),
                      hellinger_cell(s, "hellinger_moving_acceleration"));
  return md + "\n";
}

// GENEA's numerical evaluation (eval/genea.h), when evaluate ran with --genea.
std::string genea_markdown(const nlohmann::json& metrics) {
  if (!metrics.contains("genea") || !metrics["genea"].value("section", true)) return "";
  const auto& g = metrics["genea"];
  const auto& p = g["parameters"];
  const std::string left_out =
      p.value("literal", false)
          ? fmt::format(
                "GENEA's scripts to the letter: the flattened positions' columns [:, {}:], "
                "the last frame dropped as PyMO's down-sampler does",
                kGeneaLiteralFirstColumn)
          : fmt::format("the fixed hips, {}, left out",
                        fmt::join(p["histograms_leave_out"].get<std::vector<std::string>>(), ", "));
  std::string md = fmt::format(
      "## GENEA's numerical evaluation\n\nAs the genea_numerical_evaluations scripts compute "
      "it (eval/README.md): joint positions in cm at 30 fps, one sequence per file; average "
      "acceleration and jerk as mean ± standard deviation over sequences; histograms of the "
      "velocity and acceleration norms in bins of {} up to {} ({}) "
      "and their Hellinger distance to the real motion's (for the real row: its files of even "
      "index against those of odd index, what two real samples score).\n\n| system | sequences | "
      "acceleration cm/s² | jerk cm/s³ | Hellinger velocity | Hellinger acceleration | past "
      "the last bin (velocity, acceleration) |\n| --- | --- | --- | --- | --- | --- | --- |\n",
      p["bin_width"].get<double>(), p["bin_max"].get<double>(), left_out);
  auto distance = [](const nlohmann::json& s, const std::string& h) {
    const std::string split = "split_half_hellinger_" + h;
    if (s.contains(split))
      return s[split].is_number() ? fmt::format("(split-half {:.4f})", s[split].get<double>())
                                  : std::string("–");
    const auto& v = s["hellinger_" + h];
    return v.is_number() ? fmt::format("{:.4f}", v.get<double>()) : std::string("–");
  };
  for (const auto& s : g["systems"])
    md += fmt::format(
        "| {} | {} | {:.2f} ± {:.2f} | {:.1f} ± {:.1f} | {} | {} | {:.1f}%, "
        "{:.1f}% |\n",
        s["name"].get<std::string>(), s["sequences"].get<int>(),
        s["acceleration"]["mean"].get<double>(), s["acceleration"]["std"].get<double>(),
        s["jerk"]["mean"].get<double>(), s["jerk"]["std"].get<double>(), distance(s, "velocity"),
        distance(s, "acceleration"), 100 * s["beyond_last_bin"]["velocity"].get<double>(),
        100 * s["beyond_last_bin"]["acceleration"].get<double>());
  return md + "\n";
}

// Each sampling of the systems scored over several (evaluate --pool) on its own: how far one
// sampling's figures move from the next.
std::string samplings_markdown(const nlohmann::json& metrics) {
  std::string rows;
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("samplings")) continue;
    for (const auto& one : s["samplings"])
      rows += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                          s["name"].get<std::string>(), one["dir"].get<std::string>(),
                          one["clips"].get<int>(), number_or_dash(one["fgd"], "{:.3f}"),
                          number_or_dash(one["speed_ratio_to_real"], "{:.2f}"),
                          number_or_dash(one["accel_ratio_to_real"], "{:.2f}"),
                          number_or_dash(one["jerk_ratio_to_real"], "{:.2f}"),
                          number_or_dash(one["hands_speed_p90_ratio_to_real"], "{:.2f}"),
                          number_or_dash(one["hands_speed_p95_ratio_to_real"], "{:.2f}"));
  }
  if (rows.empty()) return "";
  return "## Samplings\n\nA system given as several folders of one name (`evaluate --pool`) is "
         "scored over all their clips\ntogether above; here each folder alone, × real where "
         "marked.\n\n| system | sampling | clips | FGD | speed × real | accel × real | jerk × "
         "real | hands p90 × real | hands p95 × real |\n| --- | --- | --- | --- | --- | --- | --- "
         "| --- | --- |\n" +
         rows + "\n";
}

}  // namespace

std::string metrics_markdown(const nlohmann::json& metrics) {
  std::string md = "# Evaluation\n\n| system | clips |";
  for (const MetricName& m : kMotionMetrics) md += fmt::format(" {} |", m.title);
  // GENEA's Hellinger distances of the velocity and acceleration histograms (eval/genea.h), the
  // i-th system's at genea.systems[i]; the real row's is its split-half.
  const nlohmann::json* genea = metrics.contains("genea") ? &metrics["genea"]["systems"] : nullptr;
  if (genea) md += " Hellinger velocity ↓ | Hellinger acceleration ↓ |";
  md += "\n| --- | --- |";
  for (int i = 0; i < kMotionMetricCount + (genea ? 2 : 0); ++i) md += " --- |";
  md += "\n";
  auto hellinger = [&](size_t i, const char* h) {
    if (!genea || i >= genea->size()) return std::string(" – |");
    return " " + hellinger_cell((*genea)[i], std::string("hellinger_") + h) + " |";
  };
  auto cell = [](const nlohmann::json& m) {
    if (!m["value"].is_number()) return std::string(m.contains("not_applicable") ? "n/a" : "–");
    std::string c = metric_number(m["value"].get<double>());
    if (m["ci95"].is_array())
      c += " [" + metric_number(m["ci95"][0].get<double>()) + ", " +
           metric_number(m["ci95"][1].get<double>()) + "]";
    if (m.contains("ratio_to_real") && m["ratio_to_real"].is_number())
      c += fmt::format(" ({:.2f}× real)", m["ratio_to_real"].get<double>());
    if (m.contains("split_half") && m["split_half"].is_number())
      c += fmt::format(" (split-half {:.3f})", m["split_half"].get<double>());
    return c;
  };
  bool not_applicable = false;
  for (size_t i = 0; i < metrics["systems"].size(); ++i) {
    const auto& s = metrics["systems"][i];
    md += fmt::format("| {} | {} |", s["name"].get<std::string>(), s["clips"].get<int>());
    for (const MetricName& m : kMotionMetrics) {
      md += " " + cell(s[m.key]) + " |";
      not_applicable = not_applicable || s[m.key].contains("not_applicable");
    }
    if (genea) md += hellinger(i, "velocity") + hellinger(i, "acceleration");
    md += "\n";
  }
  if (not_applicable)
    md +=
        "\nn/a: the metric needs both people's motion, and the test split's sessions record "
        "one person (Photoreal); the others are on that person.\n";
  md +=
      "\nValues with 95% intervals over clips (clip means: a bootstrap; FGD and FDD: "
      "half-samples\nwithout replacement, eval/README.md). The `real` row is the test split's own "
      "motion (FGD and FDD\nagainst itself are 0, with the split-half noise floor). Speed, "
      "acceleration and jerk\nare means over all joints and frames through forward kinematics, "
      "with each system's ratio to real. Hellinger: GENEA's distance of the joint velocity and "
      "acceleration histograms\nto the real motion's (eval/genea.h; the real row's, its files of "
      "even index against those of odd index).\n\n";
  md += samplings_markdown(metrics);
  md += breakdown_markdown(metrics);
  md += hellinger_breakdown_markdown(metrics);
  md += interaction_markdown(metrics);
  md += genea_markdown(metrics);
  md += "## Parameters\n\n";
  for (const auto& [k, v] : metrics["parameters"].items())
    md += fmt::format("- `{}`: {}\n", k, v.dump());
  md += "\nDefinitions: eval/README.md.\n";
  return md;
}

}  // namespace sa::eval
