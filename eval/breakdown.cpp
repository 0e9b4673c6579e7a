#include "eval/breakdown.h"

#include <algorithm>
#include <cmath>

namespace sa::eval {
namespace {

// j and every joint below it.
std::vector<bool> subtree(const Skeleton& s, int j) {
  std::vector<bool> in(s.size(), false);
  if (j < 0 || j >= s.size()) return in;
  in[j] = true;
  for (int k = j + 1; k < s.size(); ++k) {  // parents precede children
    if (s.parents[k] >= 0 && in[s.parents[k]]) in[k] = true;
  }
  return in;
}

// A phase profile's values, median, largest value, its phase and its ratio to the median; and
// the join's: the largest of the phases whose rows span the step from phase hop - 1 to 0 (hop -
// 2, hop - 1 and 0, PhaseProfile's convention) over the median. The data's own peaks (steps)
// may be anywhere; the join's are there.
nlohmann::json phase_summary(const std::vector<double>& v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const auto top = std::max_element(v.begin(), v.end());
  const size_t n = v.size();
  const double boundary = n >= 3 ? std::max({v[n - 2], v[n - 1], v[0]}) : *top;
  return {{"values", v},
          {"median", median},
          {"max", *top},
          {"max_phase", static_cast<int>(top - v.begin())},
          {"max_over_median", median > 0 ? *top / median : 0.0},
          {"boundary_over_median", median > 0 ? boundary / median : 0.0}};
}

}  // namespace

JointGroups joint_groups(const Skeleton& s, const JointSets& sets) {
  const int J = s.size();
  std::vector<int> group(J, 3);  // legs_feet unless found otherwise
  std::vector<bool> upper(J, false);
  for (int j : sets.upper) upper[j] = true;
  // The upper body's subtrees: everything below an upper-body joint is upper body too.
  for (int j = 0; j < J; ++j) {
    if (s.parents[j] >= 0 && upper[s.parents[j]]) upper[j] = true;
  }
  for (int j = 0; j < J; ++j)
    if (upper[j]) group[j] = 1;
  for (int h : sets.hand) {
    auto in = subtree(s, h);
    for (int j = 0; j < J; ++j)
      if (in[j]) group[j] = 2;
  }
  auto head = subtree(s, sets.head);
  for (int j = 0; j < J; ++j)
    if (head[j]) group[j] = 0;
  for (int j = sets.head; j >= 0; j = s.parents[j]) group[j] = 0;
  group[sets.root] = 0;
  JointGroups g;
  g.names = {"torso_head", "arms", "hands", "legs_feet"};
  g.joints.resize(4);
  for (int j = 0; j < J; ++j) g.joints[group[j]].push_back(j);
  return g;
}

Eigen::MatrixXd difference_norms(const Eigen::MatrixXd& p, double fps, int order) {
  static const double kCoefficients[4][4] = {{1}, {-1, 1}, {1, -2, 1}, {-1, 3, -3, 1}};
  const int64_t F = p.rows(), J = p.cols() / 3;
  if (F <= order || order < 0 || order > 3) return Eigen::MatrixXd(0, J);
  Eigen::MatrixXd out(F - order, J);
  const double scale = std::pow(fps, order);
  for (int64_t f = 0; f + order < F; ++f) {
    for (int64_t j = 0; j < J; ++j) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (int k = 0; k <= order; ++k)
        d += kCoefficients[order][k] * p.block<1, 3>(f + k, 3 * j).transpose();
      out(f, j) = d.norm() * scale;
    }
  }
  return out;
}

void PhaseProfile::add(const Eigen::MatrixXd& jerk_norms, int64_t start) {
  if (hop <= 0 || jerk_norms.cols() == 0) return;
  for (int64_t f = 0; f < jerk_norms.rows(); ++f) {
    const int64_t phase = (start + f + 1) % hop;
    sum[phase] += jerk_norms.row(f).mean();
    ++count[phase];
  }
}

std::vector<double> PhaseProfile::means() const {
  std::vector<double> m(hop, 0.0);
  for (int k = 0; k < hop; ++k) m[k] = count[k] ? sum[k] / count[k] : 0.0;
  return m;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = q / 100.0 * double(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (at - double(lo)) * (values[hi] - values[lo]);
}

nlohmann::json kinematics_breakdown(const std::vector<KinematicsSample>& samples,
                                    const JointGroups& groups, const Skeleton& skeleton, int hop) {
  const int J = skeleton.size();
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(J), accel = Eigen::VectorXd::Zero(J),
                  jerk = Eigen::VectorXd::Zero(J);
  int64_t nv = 0, na = 0, nj = 0;
  PhaseProfile phase(hop);
  std::vector<PhaseProfile> group_phase(groups.names.size(), PhaseProfile(hop));
  std::vector<std::vector<double>> group_speeds(groups.names.size());  // every frame and joint
  for (const auto& s : samples) {
    if (hop > 0 && s.jerk->cols() == J && s.jerk->rows() > 0) {
      for (size_t g = 0; g < groups.names.size(); ++g) {
        if (groups.joints[g].empty()) continue;
        Eigen::MatrixXd cols(s.jerk->rows(), groups.joints[g].size());
        for (size_t i = 0; i < groups.joints[g].size(); ++i)
          cols.col(i) = s.jerk->col(groups.joints[g][i]);
        group_phase[g].add(cols, s.start);
      }
    }
    if (s.speed && s.speed->cols() == J && s.speed->rows() > 0) {
      speed += s.speed->colwise().sum().transpose(), nv += s.speed->rows();
      for (size_t g = 0; g < groups.names.size(); ++g)
        for (int j : groups.joints[g])
          for (Eigen::Index f = 0; f < s.speed->rows(); ++f)
            group_speeds[g].push_back((*s.speed)(f, j));
    }
    if (s.accel->cols() == J && s.accel->rows() > 0)
      accel += s.accel->colwise().sum().transpose(), na += s.accel->rows();
    if (s.jerk->cols() == J && s.jerk->rows() > 0) {
      jerk += s.jerk->colwise().sum().transpose(), nj += s.jerk->rows();
      phase.add(*s.jerk, s.start);
    }
  }
  if (nv) speed /= double(nv);
  if (na) accel /= double(na);
  if (nj) jerk /= double(nj);
  nlohmann::json out;
  nlohmann::json by_group = nlohmann::json::object();
  for (size_t g = 0; g < groups.names.size(); ++g) {
    const auto& js = groups.joints[g];
    if (js.empty()) continue;
    double v = 0, a = 0, k = 0;
    std::vector<std::string> names;
    for (int j : js) v += speed[j], a += accel[j], k += jerk[j], names.push_back(skeleton.names[j]);
    by_group[groups.names[g]] = {{"speed", v / js.size()},
                                 {"speed_p90", percentile(group_speeds[g], 90)},
                                 {"speed_p95", percentile(group_speeds[g], 95)},
                                 {"accel", a / js.size()},
                                 {"jerk", k / js.size()},
                                 {"joints", names}};
    if (hop > 0) {
      const nlohmann::json ph = phase_summary(group_phase[g].means());
      by_group[groups.names[g]]["jerk_phase_max_over_median"] = ph["max_over_median"];
      by_group[groups.names[g]]["jerk_phase_max_phase"] = ph["max_phase"];
      by_group[groups.names[g]]["jerk_phase_boundary_over_median"] = ph["boundary_over_median"];
    }
  }
  out["by_group"] = by_group;
  nlohmann::json pv = nlohmann::json::object(), pa = nlohmann::json::object(),
                 pj = nlohmann::json::object();
  for (int j = 0; j < J; ++j)
    pv[skeleton.names[j]] = speed[j], pa[skeleton.names[j]] = accel[j],
    pj[skeleton.names[j]] = jerk[j];
  out["speed_per_joint"] = pv;
  out["accel_per_joint"] = pa;
  out["jerk_per_joint"] = pj;
  if (hop > 0) {
    out["jerk_by_phase"] = phase_summary(phase.means());
    out["jerk_by_phase"]["hop"] = hop;
  }
  return out;
}

nlohmann::json session_breakdown(const std::vector<KinematicsSample>& samples,
                                 const std::vector<std::string>& sessions,
                                 const JointGroups& groups, const Skeleton& skeleton) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::string> order;
  for (const std::string& s : sessions)
    if (std::find(order.begin(), order.end(), s) == order.end()) order.push_back(s);
  for (const std::string& id : order) {
    std::vector<KinematicsSample> own;
    for (size_t i = 0; i < samples.size() && i < sessions.size(); ++i)
      if (sessions[i] == id) own.push_back(samples[i]);
    nlohmann::json k = kinematics_breakdown(own, groups, skeleton, 0);
    nlohmann::json row = {{"person_clips", static_cast<int>(own.size())}};
    // Every sample has every joint, so the mean over joints of their means is the mean over
    // every frame and joint.
    for (const char* q : {"speed", "accel", "jerk"}) {
      double sum = 0;
      for (const auto& [n, v] : k[std::string(q) + "_per_joint"].items()) sum += v.get<double>();
      row[q] = skeleton.size() ? sum / skeleton.size() : 0.0;
    }
    for (auto& [g, v] : k["by_group"].items()) v.erase("joints");
    row["by_group"] = k["by_group"];
    out[id] = row;
  }
  return out;
}

std::vector<SessionRow> session_rows(const nlohmann::json& metrics) {
  auto sessions_of = [](const nlohmann::json& s) -> const nlohmann::json* {
    return s.contains("kinematics") && s["kinematics"].contains("by_session")
               ? &s["kinematics"]["by_session"]
               : nullptr;
  };
  const nlohmann::json* order = nullptr;
  for (const auto& s : metrics["systems"])
    if ((order = sessions_of(s))) break;
  std::vector<SessionRow> rows;
  if (!order) return rows;
  for (const auto& [id, unused] : order->items())
    for (const auto& s : metrics["systems"])
      if (const nlohmann::json* own = sessions_of(s); own && own->contains(id))
        rows.push_back({id, s["name"].get<std::string>(), &(*own)[id]});
  return rows;
}

namespace {

// a over b; null where the real value b is still (below kStill): a synthetic corpus's seated
// legs move 1e-13 m/s³, and a ratio to rounding error says nothing.
nlohmann::json ratio(const nlohmann::json& a, const nlohmann::json& b) {
  return b.get<double>() >= kStill ? nlohmann::json(a.get<double>() / b.get<double>())
                                   : nlohmann::json();
}

// "<q>_ratio_to_real" beside speed (its mean, p90, p95), accel and jerk of each group of
// `by_group`.
void add_group_ratios(nlohmann::json& by_group, const nlohmann::json& real) {
  for (auto& [g, v] : by_group.items()) {
    if (!real.contains(g)) continue;
    for (const char* k : {"speed", "speed_p90", "speed_p95", "accel", "jerk"})
      if (v.contains(k) && real[g].contains(k))
        v[std::string(k) + "_ratio_to_real"] = ratio(v[k], real[g][k]);
  }
}

}  // namespace

void add_breakdown_ratios(nlohmann::json& system, const nlohmann::json& real) {
  add_group_ratios(system["by_group"], real["by_group"]);
  if (system.contains("by_session") && real.contains("by_session")) {
    nlohmann::json worst;
    for (auto& [id, v] : system["by_session"].items()) {
      if (!real["by_session"].contains(id)) continue;
      const auto& r = real["by_session"][id];
      for (const char* k : {"speed", "accel", "jerk"})
        v[std::string(k) + "_ratio_to_real"] = ratio(v[k], r[k]);
      add_group_ratios(v["by_group"], r["by_group"]);
      const auto& j = v["jerk_ratio_to_real"];
      if (j.is_number() && (worst.is_null() || j.get<double>() > worst["value"].get<double>()))
        worst = {{"session", id}, {"value", j}};
    }
    system["by_session_jerk_ratio_max"] = worst;
  }
  nlohmann::json r = nlohmann::json::object();
  if (!system.contains("jerk_per_joint") || !real.contains("jerk_per_joint")) return;
  for (auto& [n, v] : system["jerk_per_joint"].items())
    if (real["jerk_per_joint"].contains(n)) r[n] = ratio(v, real["jerk_per_joint"][n]);
  system["jerk_per_joint_ratio_to_real"] = r;
}

}  // namespace sa::eval
