#include "experiments/runs_report.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.h"
#include "core/fs_util.h"
#include "experiments/html_tables.h"

namespace sa::exp {
namespace {

namespace fs = std::filesystem;

struct Point {
  double step, value;
};

struct Run {
  std::string dir, name;
  std::vector<Point> loss, val;
  std::vector<double> samples_per_s;
  double first_time = NAN, last_time = NAN;
  int64_t last_step = 0;
  std::map<std::string, std::string> config;  // flattened: "train.lr" -> "0.0001"
};

void flatten(const YAML::Node& n, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n)
      flatten(
          kv.second,
          prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>(),
          out);
  } else if (n.IsSequence()) {
    std::string v;
    for (const auto& e : n)
      v += (v.empty() ? "" : ", ") + (e.IsScalar() ? e.as<std::string>() : "…");
    out[prefix] = "[" + v + "]";
  } else if (n.IsScalar()) {
    out[prefix] = n.as<std::string>();
  }
}

Run read_run(const std::string& dir) {
  Run r;
  r.dir = dir;
  r.name = fs::path(dir).lexically_normal().filename().string();
  if (r.name.empty() || r.name == ".") r.name = fs::path(dir).lexically_normal().string();
  const std::string path = dir + "/metrics.jsonl";
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no such file (not a `train` run folder)");
  int lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      continue;  // a line cut by a kill, as train's own reader drops it
    }
    if (!j.contains("step")) continue;
    ++lines;
    const double step = j["step"].get<double>();
    r.last_step = std::max(r.last_step, j["step"].get<int64_t>());
    if (j.contains("loss")) r.loss.push_back({step, j["loss"].get<double>()});
    if (j.contains("val_loss")) r.val.push_back({step, j["val_loss"].get<double>()});
    if (j.contains("samples_per_s")) r.samples_per_s.push_back(j["samples_per_s"].get<double>());
    if (j.contains("wall_time")) {
      const double t = j["wall_time"].get<double>();
      if (std::isnan(r.first_time)) r.first_time = t;
      r.last_time = t;
    }
  }
  if (lines == 0) throw InputError(path + ": no logged step");
  if (fs::is_regular_file(dir + "/config.yaml")) {
    try {
      flatten(YAML::LoadFile(dir + "/config.yaml"), "", r.config);
    } catch (const YAML::Exception& e) {
      throw InputError(fmt::format("{}/config.yaml: not valid YAML: {}", dir, e.what()));
    }
  }
  return r;
}

std::string number(double v) {
  if (std::isnan(v)) return "–";
  return std::abs(v) >= 1e4 || (v != 0 && std::abs(v) < 1e-3) ? fmt::format("{:.4g}", v)
                                                              : fmt::format("{:.5g}", v);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The config keys whose values differ between runs (a key a run lacks counts as differing);
// the run folder and name are the runs' identities, not settings.
std::vector<std::string> differing_keys(const std::vector<Run>& runs) {
  std::set<std::string> keys;
  for (const Run& r : runs)
    for (const auto& [k, v] : r.config) keys.insert(k);
  std::vector<std::string> out;
  for (const std::string& k : keys) {
    if (k == "run.dir" || k == "run.name") continue;
    std::set<std::string> values;
    for (const Run& r : runs) values.insert(r.config.count(k) ? r.config.at(k) : "–");
    if (values.size() > 1) out.push_back(k);
  }
  return out;
}

const char* kColours[] = {"#e4572e", "#2e86de", "#17a589", "#8e44ad",
                          "#f39c12", "#555555", "#c0392b", "#27ae60"};

// The figure: loss and val_loss of every run against the step, log-scaled.
std::string curves_svg(const std::vector<Run>& runs) {
  const double W = 900, H = 420, left = 70, right = 200, top = 20, bottom = 50;
  double max_step = 1, lo = INFINITY, hi = -INFINITY;
  for (const Run& r : runs) {
    for (const auto* pts : {&r.loss, &r.val}) {
      for (const Point& p : *pts) {
        max_step = std::max(max_step, p.step);
        if (p.value > 0) lo = std::min(lo, p.value), hi = std::max(hi, p.value);
      }
    }
  }
  if (!(lo < hi)) lo = (std::isfinite(lo) ? lo : 1) / 2, hi = lo * 4;
  const double ylo = std::floor(std::log10(lo) * 4) / 4, yhi = std::ceil(std::log10(hi) * 4) / 4;
  auto X = [&](double s) { return left + s / max_step * (W - left - right); };
  auto Y = [&](double v) {
    return top + (yhi - std::log10(std::max(v, 1e-300))) / (yhi - ylo) * (H - top - bottom);
  };
  std::string svg = fmt::format(
      "<svg id='runs-curves' width='{}' height='{}' xmlns='http://www.w3.org/2000/svg' "
      "font-size='11' data-log10-range='{} {}' data-max-step='{}'>",
      W, H, ylo, yhi, max_step);
  svg += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#999'/>", left,
                     top, W - left - right, H - top - bottom);
  for (int k = 0; k <= 5; ++k) {  // steps
    const double s = max_step * k / 5;
    svg += fmt::format(
        "<line x1='{0}' y1='{1}' x2='{0}' y2='{2}' stroke='#eee'/><text x='{0}' y='{3}' "
        "text-anchor='middle' fill='#555'>{4}</text>",
        X(s), top, H - bottom, H - bottom + 16, number(std::round(s)));
  }
  for (int e = static_cast<int>(std::floor(ylo)); e <= static_cast<int>(std::ceil(yhi)); ++e) {
    for (double m : {1.0, 2.0, 5.0}) {  // 1-2-5 per decade
      const double v = m * std::pow(10.0, e);
      if (std::log10(v) < ylo - 1e-9 || std::log10(v) > yhi + 1e-9) continue;
      svg += fmt::format(
          "<line x1='{0}' y1='{1}' x2='{2}' y2='{1}' stroke='#eee'/><text x='{3}' y='{4}' "
          "text-anchor='end' fill='#555'>{5}</text>",
          left, Y(v), W - right, left - 6, Y(v) + 4, number(v));
    }
  }
  svg += fmt::format("<text x='{}' y='{}' text-anchor='middle' fill='#333'>step</text>",
                     (left + W - right) / 2, H - 12);
  svg += fmt::format(
      "<text x='14' y='{}' fill='#333' transform='rotate(-90 14 {})' "
      "text-anchor='middle'>loss (log)</text>",
      (top + H - bottom) / 2, (top + H - bottom) / 2);
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    const char* c = kColours[i % 8];
    auto line = [&](const std::vector<Point>& pts, const char* cls, const char* dash) {
      std::string p;
      for (const Point& q : pts) p += fmt::format("{:.1f},{:.1f} ", X(q.step), Y(q.value));
      return fmt::format(
          "<polyline class='{}' data-run='{}' data-points='{}' points='{}' fill='none' "
          "stroke='{}' stroke-width='1.6'{}/>",
          cls, html_escape(r.name), pts.size(), p, c, dash);
    };
    svg += line(r.loss, "loss", "");
    if (!r.val.empty()) {
      svg += line(r.val, "val_loss", " stroke-dasharray='5,3'");
      for (const Point& q : r.val)
        svg += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='2.5' fill='{}'/>", X(q.step),
                           Y(q.value), c);
    }
    const double ly = top + 14 + 18 * i;
    svg += fmt::format(
        "<line x1='{0}' y1='{1}' x2='{2}' y2='{1}' stroke='{3}' stroke-width='2'/><text "
        "x='{4}' y='{5}'>{6}</text>",
        W - right + 12, ly, W - right + 36, c, W - right + 42, ly + 4, html_escape(r.name));
  }
  svg += fmt::format("<text x='{}' y='{}' fill='#555'>solid: loss; dashed: val_loss</text>",
                     W - right + 12, top + 14 + 18 * runs.size() + 6);
  return svg + "</svg>";
}

}  // namespace

RunsReport runs_report(const std::vector<std::string>& run_dirs, const std::string& title) {
  if (run_dirs.empty()) throw UsageError("report: --runs: give at least one run folder");
  std::vector<Run> runs;
  for (const std::string& d : run_dirs) runs.push_back(read_run(d));
  // Folders of the same name (a/run, b/run) are told apart by their paths.
  std::map<std::string, int> seen;
  for (const Run& r : runs) ++seen[r.name];
  for (Run& r : runs)
    if (seen[r.name] > 1) r.name = fs::path(r.dir).lexically_normal().string();
  const std::vector<std::string> keys = differing_keys(runs);

  std::vector<std::string> header = {"run",           "steps",     "loss",     "val_loss",
                                     "best val_loss", "samples/s", "wall time"};
  for (const std::string& k : keys) header.push_back(k);
  std::vector<std::vector<std::string>> rows;
  for (const Run& r : runs) {
    std::string best = "–";
    if (!r.val.empty()) {
      const Point b =
          *std::min_element(r.val.begin(), r.val.end(),
                            [](const Point& x, const Point& y) { return x.value < y.value; });
      best = fmt::format("{} (step {})", number(b.value), static_cast<int64_t>(b.step));
    }
    const double wall = r.last_time - r.first_time;
    std::vector<std::string> row = {r.name,
                                    std::to_string(r.last_step),
                                    r.loss.empty() ? "–" : number(r.loss.back().value),
                                    r.val.empty() ? "–" : number(r.val.back().value),
                                    best,
                                    number(median(r.samples_per_s)),
                                    std::isnan(wall) ? "–" : fmt::format("{:.0f} s", wall)};
    for (const std::string& k : keys) row.push_back(r.config.count(k) ? r.config.at(k) : "–");
    rows.push_back(row);
  }
  RunsReport out;
  std::string& md = out.markdown;
  md = "|";
  for (const auto& h : header) md += " " + h + " |";
  md += "\n|";
  for (size_t i = 0; i < header.size(); ++i) md += " --- |";
  md += "\n";
  for (const auto& row : rows) {
    md += "|";
    for (const auto& c : row) md += " " + c + " |";
    md += "\n";
  }
  std::string& h = out.html;
  h = "<!doctype html><html><head><meta charset='utf-8'><title>" + html_escape(title) +
      "</title><style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px "
      "8px;font-size:13px}.note{color:#666;font-size:12px}</style></head><body><h1>" +
      html_escape(title) + "</h1>" + curves_svg(runs) +
      "<div style='overflow-x:auto'><table id='runs-table'><tr>";
  for (const auto& c : header) h += "<th>" + html_escape(c) + "</th>";
  h += "</tr>";
  for (const auto& row : rows) {
    h += "<tr>";
    for (const auto& c : row) h += "<td>" + html_escape(c) + "</td>";
    h += "</tr>";
  }
  h += "</table></div><p class=note>Each run's last logged step, loss and val_loss, its best "
       "val_loss, "
       "the median samples/s and the wall time between its first and last logged step "
       "(metrics.jsonl), and the config keys on which the runs differ (config.yaml). Runs: ";
  for (const Run& r : runs) h += "<code>" + html_escape(r.dir) + "</code> ";
  h += "</p></body></html>\n";
  return out;
}

std::string write_runs_report(const std::string& out, const std::vector<std::string>& run_dirs,
                              const std::string& title) {
  RunsReport r = runs_report(run_dirs, title);
  write_file_atomic(out, r.html);
  return r.markdown;
}

}  // namespace sa::exp
