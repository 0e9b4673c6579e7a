#include "experiments/run_summary.h"

#include "eval/metric_names.h"

namespace sa::exp {
namespace {

// A system's row of metrics.json as done.json keeps it: value, interval, ratio to real.
nlohmann::json summary_metrics(const nlohmann::json& sys) {
  nlohmann::json m = nlohmann::json::object();
  for (const eval::MetricName& name : eval::kMotionMetrics) {
    const char* k = name.key;
    m[k] = {{"value", sys[k]["value"]}, {"ci95", sys[k]["ci95"]}};
    if (sys[k].contains("not_applicable")) m[k]["not_applicable"] = sys[k]["not_applicable"];
    if (sys[k].contains("ratio_to_real")) m[k]["ratio_to_real"] = sys[k]["ratio_to_real"];
    if (sys[k].contains("split_half")) m[k]["split_half"] = sys[k]["split_half"];
  }
  return m;
}

// The interaction metrics without their per-clip values.
nlohmann::json summary_interaction(const nlohmann::json& in) {
  nlohmann::json out = nlohmann::json::object();
  if (!in.is_object()) return out;
  for (const auto& [k, v] : in.items())
    if (v.is_object() && v.contains("value"))
      out[k] = {{"value", v["value"]}, {"ci95", v["ci95"]}, {"clips", v["clips"]}};
  return out;
}

}  // namespace

// done.json's figures from the run's metrics.json: the system's and the real rows' summaries.
nlohmann::json run_summary(const SweepRun& r, const nlohmann::json& metrics) {
  nlohmann::json done = {{"id", r.id}, {"seed", r.seed}};
  nlohmann::json axes = nlohmann::json::object();
  for (const auto& [k, v] : r.axis_values) axes[k] = v;
  done["axes"] = axes;
  const auto& sys = metrics["systems"][1];
  done["metrics"] = summary_metrics(sys);
  done["clips"] = sys["clips"];
  done["interaction"] = summary_interaction(sys.value("interaction", nlohmann::json()));
  if (sys.contains("constraints")) done["constraints"] = sys["constraints"];
  if (sys.contains("kinematics") && sys["kinematics"].contains("by_session_jerk_ratio_max"))
    done["jerk_ratio_worst_session"] = sys["kinematics"]["by_session_jerk_ratio_max"];
  // The real motion's rows, the same in every run: the report's reference lines.
  const auto& real = metrics["systems"][0];
  done["real"] = {{"metrics", summary_metrics(real)},
                  {"interaction", summary_interaction(real.value("interaction", nlohmann::json()))},
                  {"interaction_unrelated",
                   summary_interaction(real.value("interaction_unrelated", nlohmann::json()))}};
  return done;
}

// The judge's mean scores over a run's directions (judge.json).
nlohmann::json judge_summary(const nlohmann::json& jj) {
  double layout = 0, behaviour = 0;
  int nl = 0, nb = 0;
  for (const auto& d : jj["directions"]) {
    if (d["layout"].is_number()) layout += d["layout"].get<double>(), ++nl;
    for (const auto& b : d["behaviour"]) behaviour += b.get<double>(), ++nb;
  }
  return {{"layout_plausibility", nl ? nlohmann::json(layout / nl) : nlohmann::json()},
          {"behaviour_appropriateness", nb ? nlohmann::json(behaviour / nb) : nlohmann::json()},
          {"judge_backend", jj["backend"]}};
}

}  // namespace sa::exp
