#include "experiments/report.h"

#include <fmt/format.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/fs_util.h"
#include "core/log.h"
#include "eval/metric_names.h"

namespace sa::exp {
namespace {

namespace fs = std::filesystem;

struct MetricInfo {
  const char* key;
  const char* title;
};
// The motion metrics: their keys and plain titles (eval/metric_names.h).
struct MotionMetric {
  const char* key;
  const char* title;
};
const std::vector<MotionMetric> kMetrics = [] {
  std::vector<MotionMetric> v;
  for (const eval::MetricName& m : eval::kMotionMetrics) v.push_back({m.key, m.plain});
  return v;
}();
const int kMetricCount = static_cast<int>(kMetrics.size());

// " (1.23x real)" when the metric carries its ratio to the real motion.
std::string ratio(const nlohmann::json& m) {
  return m.contains("ratio_to_real") && m["ratio_to_real"].is_number()
             ? fmt::format(" ({:.2f}x real)", m["ratio_to_real"].get<double>())
             : "";
}

std::string num(const nlohmann::json& v) {
  return v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : "";
}

void plot(const Sweep& s, const std::vector<nlohmann::json>& done, const std::string& path) {
  const int W = 420, H = 260, cols = 4, rows = (kMetricCount + cols - 1) / cols;
  cv::Mat img(rows * H, cols * W, CV_8UC3, cv::Scalar(255, 255, 255));
  bool numeric = s.axes.size() == 1;
  std::vector<double> xs;
  for (const auto& d : done) {
    std::string v = d.is_null() ? "" : d["axes"].value(s.axes[0], "");
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    numeric = numeric && !v.empty() && *end == '\0';
    xs.push_back(x);
  }
  for (size_t i = 0; i < xs.size() && !numeric; ++i) xs[i] = static_cast<double>(i);
  double xlo = *std::min_element(xs.begin(), xs.end()),
         xhi = *std::max_element(xs.begin(), xs.end());
  if (xhi - xlo < 1e-12) xlo -= 0.5, xhi += 0.5;
  for (int m = 0; m < kMetricCount; ++m) {
    cv::Rect cell((m % cols) * W, (m / cols) * H, W, H);
    cv::Mat panel = img(cell);
    const int L = 60, R = 20, T = 30, B = 40;
    std::vector<double> v, lo, hi;
    for (const auto& d : done) {
      if (d.is_null()) {
        v.push_back(NAN), lo.push_back(NAN), hi.push_back(NAN);
        continue;
      }
      const auto& mm = d["metrics"].value(kMetrics[m].key, nlohmann::json::object());
      if (!mm.contains("value") || !mm["value"].is_number()) {  // older run, or n/a
        v.push_back(NAN), lo.push_back(NAN), hi.push_back(NAN);
        continue;
      }
      v.push_back(mm["value"].get<double>());
      lo.push_back(mm["ci95"].is_array() ? mm["ci95"][0].get<double>() : v.back());
      hi.push_back(mm["ci95"].is_array() ? mm["ci95"][1].get<double>() : v.back());
    }
    double ylo = 1e300, yhi = -1e300;
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isnan(v[i])) ylo = std::min(ylo, lo[i]), yhi = std::max(yhi, hi[i]);
    if (ylo > yhi) ylo = 0, yhi = 1;
    if (yhi - ylo < 1e-12) ylo -= 0.5, yhi += 0.5;
    auto px = [&](double x) {
      return L + static_cast<int>((x - xlo) / (xhi - xlo) * (W - L - R - 20)) + 10;
    };
    auto py = [&](double y) {
      return H - B - static_cast<int>((y - ylo) / (yhi - ylo) * (H - T - B));
    };
    cv::rectangle(panel, {L, T}, {W - R, H - B}, cv::Scalar(200, 200, 200));
    cv::putText(panel, kMetrics[m].title, {L, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    cv::putText(panel, fmt::format("{:.3g}", yhi), {4, T + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                cv::Scalar(90, 90, 90));
    cv::putText(panel, fmt::format("{:.3g}", ylo), {4, H - B}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                cv::Scalar(90, 90, 90));
    cv::Point prev(-1, -1);
    for (size_t i = 0; i < v.size(); ++i) {
      if (std::isnan(v[i])) continue;
      cv::Point p(px(xs[i]), py(v[i]));
      cv::line(panel, {p.x, py(lo[i])}, {p.x, py(hi[i])}, cv::Scalar(180, 130, 60), 1, cv::LINE_AA);
      cv::circle(panel, p, 4, cv::Scalar(180, 90, 20), -1, cv::LINE_AA);
      if (numeric && prev.x >= 0) cv::line(panel, prev, p, cv::Scalar(180, 90, 20), 2, cv::LINE_AA);
      prev = p;
      std::string label = done[i]["axes"].value(s.axes[0], "");
      cv::putText(panel, label.substr(0, 12), {p.x - 18, H - B + 16}, cv::FONT_HERSHEY_SIMPLEX,
                  0.35, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    }
    cv::putText(panel, s.axes[0], {W / 2 - 20, H - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(60, 60, 60));
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  write_file_atomic(path, std::string(png.begin(), png.end()));
}

// "v [lo, hi]" with `digits` decimals, "v" without an interval, "–" without a value.
std::string cell(const nlohmann::json& m, int digits) {
  if (m.is_object() && m.contains("not_applicable")) return "n/a";
  if (!m.is_object() || !m.contains("value") || !m["value"].is_number()) return "–";
  std::string c = fmt::format("{:.{}f}", m["value"].get<double>(), digits);
  if (m.contains("ci95") && m["ci95"].is_array())
    c += fmt::format(" [{:.{}f}, {:.{}f}]", m["ci95"][0].get<double>(), digits,
                     m["ci95"][1].get<double>(), digits);
  return c;
}

const MetricInfo kInteraction[] = {{"gaze_at_partner", "gaze at partner ↑"},
                                   {"nod_rate_per_min", "nods / min"},
                                   {"nods_while_listening", "nods while listening ↑"},
                                   {"listening_nod_rate_per_min", "nods / listening min"},
                                   {"nod_recall", "nod recall ↑"},
                                   {"nod_recall_chance", "nod recall by chance"},
                                   {"phrase_end_recall", "phrase-end recall ↑"},
                                   {"phrase_end_recall_chance", "phrase-end recall by chance"},
                                   {"imitation", "imitation ↑"},
                                   {"mirror_recall", "mirror recall ↑"},
                                   {"mirror_recall_chance", "mirror recall by chance"}};

// The paper's comparison (its main table and the τ ablation): the motion metrics, the
// interaction metrics and the director's constraint errors per run, under the real motion's
// rows (from the first finished run: every run evaluates the same test split).
nlohmann::json paper_table(const Sweep& s, const std::vector<nlohmann::json>& done) {
  const nlohmann::json* real = nullptr;
  for (const auto& d : done)
    if (!d.is_null() && d.contains("real")) {
      real = &d["real"];
      break;
    }
  std::vector<std::string> header = {"system", "FGD ↓",      "BeatAlign ↑", "FDD ↓",
                                     "DMSS ↑", "Div_k rad²", "accel ×real", "jerk ×real"};
  for (const auto& m : kInteraction) header.push_back(m.title);
  header.insert(header.end(), {"gaze error °", "root error m"});
  nlohmann::json rows = nlohmann::json::array();
  auto ratio_cell = [](const nlohmann::json& m) {
    return m.is_object() && m.contains("ratio_to_real") && m["ratio_to_real"].is_number()
               ? fmt::format("{:.2f}", m["ratio_to_real"].get<double>())
               : std::string("1.00");
  };
  auto field = [](const nlohmann::json& j, const char* k) {
    return j.is_object() ? j.value(k, nlohmann::json()) : nlohmann::json();
  };
  auto row = [&](const std::string& label, const nlohmann::json& metrics,
                 const nlohmann::json& interaction, const nlohmann::json& constraints) {
    std::vector<std::string> r = {label};
    for (const char* k : {"fgd", "beat_align", "fdd", "dmss", "div_k"}) {
      const auto m = field(metrics, k);
      r.push_back(m.is_object() && m.contains("split_half") && m["split_half"].is_number()
                      ? fmt::format("0 (split-half {:.3f})", m["split_half"].get<double>())
                      : cell(m, std::string(k) == "div_k" ? 4 : 3));
    }
    for (const char* k : {"accel", "jerk"})
      r.push_back(field(metrics, k).is_object() ? ratio_cell(metrics[k]) : std::string("–"));
    for (const auto& m : kInteraction) r.push_back(cell(field(interaction, m.key), 2));
    auto c = [&](const char* a, const char* b, int digits) {
      const auto v = field(field(constraints, a), b);
      return v.is_number() ? fmt::format("{:.{}f}", v.get<double>(), digits) : std::string("–");
    };
    r.push_back(c("gaze", "angle_deg", 1));
    r.push_back(c("root", "position_error_m", 3));
    rows.push_back(r);
  };
  if (real) {
    row("real", (*real)["metrics"], (*real)["interaction"], nlohmann::json());
    row("real (unrelated pairs)", nlohmann::json(), (*real)["interaction_unrelated"],
        nlohmann::json());
  }
  for (size_t i = 0; i < s.runs.size(); ++i) {
    std::string label;
    for (const auto& [k, v] : s.runs[i].axis_values) label += (label.empty() ? "" : ", ") + v;
    if (done[i].is_null()) {
      rows.push_back(std::vector<std::string>{label, "not finished"});
      continue;
    }
    row(label, done[i]["metrics"], field(done[i], "interaction"), field(done[i], "constraints"));
  }
  return {{"sweep", s.name},
          {"command", "socialagent sweep --config " + s.file},
          {"header", header},
          {"rows", rows}};
}

std::string table_markdown(const nlohmann::json& t) {
  std::string md = "|";
  for (const auto& h : t["header"]) md += " " + h.get<std::string>() + " |";
  md += "\n|";
  for (size_t k = 0; k < t["header"].size(); ++k) md += "---|";
  md += "\n";
  for (const auto& r : t["rows"]) {
    md += "|";
    for (const auto& c : r) md += " " + c.get<std::string>() + " |";
    md += "\n";
  }
  return md;
}

// report.csv: one row per run, each metric with its interval, the ratios to real, the worst
// session's jerk, the interaction metrics and the judge's scores.
std::string csv_header(const Sweep& s) {
  std::string csv = "run";
  for (const auto& a : s.axes) csv += "," + a;
  csv += ",seed,clips";
  for (const auto& m : kMetrics) csv += fmt::format(",{0},{0}_lo,{0}_hi", m.key);
  for (const eval::MetricName& m : eval::kMotionMetrics)
    if (m.vs_real) csv += fmt::format(",{}_ratio_to_real", m.key);
  csv += ",jerk_ratio_worst_session,worst_session";
  for (const auto& m : kInteraction) csv += fmt::format(",{0},{0}_lo,{0}_hi", m.key);
  if (s.judge) csv += ",layout_plausibility,behaviour_appropriateness";
  return csv + "\n";
}

std::string csv_row(const Sweep& s, const SweepRun& r, const nlohmann::json& done) {
  std::string csv = r.id;
  for (const auto& [k, v] : r.axis_values) csv += "," + v;
  csv += fmt::format(",{}", r.seed);
  if (done.is_null()) return csv + ",not finished\n";
  csv += fmt::format(",{}", done["clips"].get<int>());
  // ",value,lo,hi" of one metric of a group of done.json ("metrics", "interaction").
  auto value_ci = [&](const char* group, const char* key) {
    const nlohmann::json mm =
        done.value(group, nlohmann::json::object()).value(key, nlohmann::json::object());
    const nlohmann::json ci = mm.value("ci95", nlohmann::json());
    return "," + num(mm.value("value", nlohmann::json())) + "," +
           (ci.is_array() ? num(ci[0]) + "," + num(ci[1]) : ",");
  };
  for (const auto& m : kMetrics) csv += value_ci("metrics", m.key);
  for (const eval::MetricName& m : eval::kMotionMetrics)
    if (m.vs_real)
      csv += "," + num(done["metrics"]
                           .value(m.key, nlohmann::json::object())
                           .value("ratio_to_real", nlohmann::json()));
  const nlohmann::json worst = done.value("jerk_ratio_worst_session", nlohmann::json());
  csv += worst.is_object() ? "," + num(worst["value"]) + "," + worst["session"].get<std::string>()
                           : std::string(",,");
  for (const auto& m : kInteraction) csv += value_ci("interaction", m.key);
  if (s.judge) {
    const auto& j = done.value("judge", nlohmann::json::object());
    csv += "," + num(j.value("layout_plausibility", nlohmann::json())) + "," +
           num(j.value("behaviour_appropriateness", nlohmann::json()));
  }
  return csv + "\n";
}

// "axis = value, ..." of a run.
std::string axes_label(const SweepRun& r) {
  std::string label;
  for (const auto& [k, v] : r.axis_values) label += (label.empty() ? "" : ", ") + k + " = " + v;
  return label;
}

// The header of report.md's tables of runs: the motion metrics (and the judge's).
std::string metrics_header(bool judge) {
  std::string md = "| system |";
  for (const auto& m : kMetrics) md += fmt::format(" {} |", m.title);
  if (judge) md += " layout plausibility | behaviour appropriateness |";
  md += "\n|---|";
  for (size_t k = 0; k < kMetricCount + (judge ? 2 : 0); ++k) md += "---|";
  return md + "\n";
}

// One row of those tables: a run's, or a variant's over its seeds (done: its done.json).
std::string metrics_row(const std::string& label, const nlohmann::json& done, bool judge) {
  std::string md = "| " + label + " |";
  if (done.is_null()) return md + " not finished |\n";
  for (const auto& m : kMetrics) {
    const auto& mm = done["metrics"].value(m.key, nlohmann::json::object());
    if (!mm.contains("value") || !mm["value"].is_number()) {
      md += mm.contains("not_applicable") ? " n/a |" : " |";
      continue;
    }
    md += " " + eval::metric_number(mm["value"].get<double>());
    if (mm["ci95"].is_array())
      md += " [" + eval::metric_number(mm["ci95"][0].get<double>()) + ", " +
            eval::metric_number(mm["ci95"][1].get<double>()) + "]";
    md += ratio(mm) + " |";
  }
  if (judge) {
    const auto& j = done.value("judge", nlohmann::json::object());
    md += " " + num(j.value("layout_plausibility", nlohmann::json())) + " | " +
          num(j.value("behaviour_appropriateness", nlohmann::json())) + " |";
  }
  return md + "\n";
}

// One run's row of report.md's first table.
std::string markdown_row(const Sweep& s, size_t i, const nlohmann::json& done) {
  std::string label = axes_label(s.runs[i]);
  if (s.runs.size() > 1 && s.runs[i].seed != s.runs[0].seed)
    label += fmt::format(" (seed {})", s.runs[i].seed);
  return metrics_row(label, done, s.judge);
}

// The variants sampled at more than one seed, each over all its samplings (<out>/pooled/); empty
// when there are none.
std::string pooled_section(const Sweep& s) {
  std::string rows;
  for (const auto& [id, runs] : seed_variants(s)) {
    if (runs.size() < 2) continue;
    std::string seeds;
    for (const SweepRun* r : runs) seeds += (seeds.empty() ? "" : ", ") + std::to_string(r->seed);
    const std::string label = axes_label(*runs[0]), f = s.out + "/pooled/" + id + "/done.json";
    rows += metrics_row(
        (label.empty() ? "all" : label) + " (seeds " + seeds + ")",
        fs::is_regular_file(f) ? nlohmann::json::parse(read_file(f)) : nlohmann::json(), false);
  }
  if (rows.empty()) return rows;
  return "\n## Over the seeds\n\nEach variant's samplings at its seeds scored together "
         "(`evaluate --pool`: all their clips, one interval); `pooled/<variant>/eval/metrics.md` "
         "has each sampling alone (\"Samplings\") and every table.\n\n" +
         metrics_header(false) + rows;
}

std::string provenance_table(const Sweep& s, const std::vector<nlohmann::json>& done) {
  std::string md =
      "\n## Provenance\n\n| run | config sha256 | git commit | seed | checkpoint sha256 | LLM "
      "backend | calls | cache hits |\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < s.runs.size(); ++i) {
    if (done[i].is_null()) continue;
    const auto& p = done[i]["provenance"];
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", s.runs[i].id,
                      p["config_sha256"].get<std::string>().substr(0, 12),
                      p["git_commit"].get<std::string>(), p["seed"].get<int64_t>(),
                      p["checkpoint_sha256"].get<std::string>().substr(0, 12),
                      p["llm_backend"].get<std::string>(), p["llm_calls"].get<long>(),
                      p["llm_cache_hits"].get<long>());
  }
  return md;
}

}  // namespace

void write_reports(const Sweep& s) {
  std::vector<nlohmann::json> done;
  for (const SweepRun& r : s.runs) {
    const std::string f = s.out + "/runs/" + r.id + "/done.json";
    done.push_back(fs::is_regular_file(f) ? nlohmann::json::parse(read_file(f)) : nlohmann::json());
  }
  std::string csv = csv_header(s);
  for (size_t i = 0; i < s.runs.size(); ++i) csv += csv_row(s, s.runs[i], done[i]);
  write_file_atomic(s.out + "/report.csv", csv);
  std::string md = fmt::format("# Sweep `{}`\n\nBase config `{}`", s.name, s.config);
  for (const auto& o : s.set) md += fmt::format(", `{}`", o);
  md += fmt::format(". {} run(s). Means with bootstrap 95% intervals over the test clips.\n\n",
                    s.runs.size()) +
        metrics_header(s.judge);
  nlohmann::json prov = nlohmann::json::object();
  for (size_t i = 0; i < s.runs.size(); ++i) {
    md += markdown_row(s, i, done[i]);
    if (!done[i].is_null()) prov[s.runs[i].id] = done[i]["provenance"];
  }
  md += pooled_section(s);
  const nlohmann::json table = paper_table(s, done);
  md +=
      "\n## The paper's comparison\n\nMotion (FGD, BeatAlign, FDD, DMSS, Div_k; acceleration and "
      "jerk as ratios to real), interaction (eval/README.md \"Interaction\") and, for directed "
      "runs, the constraint errors: the gaze angle on the frames the director asked for and the "
      "root's distance from where a move was asked to end. 95% intervals in brackets. `" +
      table["command"].get<std::string>() + "`\n\n" + table_markdown(table) + "\n";
  write_file_atomic(s.out + "/paper_table.json", table.dump(1) + "\n");
  md += "![metrics](plots/metrics.png)\n" + provenance_table(s, done);
  write_file_atomic(s.out + "/report.md", md);
  write_file_atomic(s.out + "/provenance.json", prov.dump(1) + "\n");
  fs::create_directories(s.out + "/plots");
  plot(s, done, s.out + "/plots/metrics.png");
  log::info("sweep {}: wrote {}/report.md, report.csv, paper_table.json, plots/metrics.png", s.name,
            s.out);
}

}  // namespace sa::exp
