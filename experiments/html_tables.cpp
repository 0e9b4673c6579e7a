#include "experiments/html_tables.h"

#include <fmt/format.h>

#include "eval/breakdown.h"

namespace sa::exp {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string session_table_html(const nlohmann::json& m) {
  auto num = [](const nlohmann::json& v, const char* f) {
    return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : std::string("–");
  };
  auto cell = [&](const nlohmann::json& v, const std::string& k, const char* f) {
    std::string c = "<td>" + num(v[k], f);
    if (v.contains(k + "_ratio_to_real"))
      c += v[k + "_ratio_to_real"].is_number()
               ? "<br><small>" + num(v[k + "_ratio_to_real"], "{:.2f}") + "× real</small>"
               : std::string("<br><small>real still</small>");
    return c + "</td>";
  };
  const std::vector<eval::SessionRow> rows = eval::session_rows(m);
  if (rows.empty()) return "";
  std::string h =
      "<table><tr><th>session</th><th>system</th><th>speed</th><th>accel</th><th>jerk</th>"
      "<th>jerk torso/head</th><th>arms</th><th>hands</th><th>legs/feet</th></tr>";
  for (const eval::SessionRow& row : rows) {
    const auto& v = *row.figures;
    h += "<tr><td>" + html_escape(row.session) + "</td><td>" + html_escape(row.system) + "</td>" +
         cell(v, "speed", "{:.3f}") + cell(v, "accel", "{:.3f}") + cell(v, "jerk", "{:.2f}");
    for (const char* g : {"torso_head", "arms", "hands", "legs_feet"})
      h += v["by_group"].contains(g) ? cell(v["by_group"][g], "jerk", "{:.2f}")
                                     : std::string("<td>–</td>");
    h += "</tr>";
  }
  return h +
         "</table><p class=note>Per test session: mean joint speed (m/s), acceleration (m/s²) "
         "and jerk (m/s³), and the jerk per joint group, against the same session's real "
         "motion. The pooled figures are the moving sessions'; a still session's jitter shows "
         "here.</p>";
}

std::string interaction_table_html(const nlohmann::json& m) {
  auto cell = [](const nlohmann::json& v, const char* f) {
    if (v.is_object() && v.contains("not_applicable")) return std::string("n/a");
    if (!v.is_object() || !v.contains("value") || !v["value"].is_number()) return std::string("–");
    std::string c = fmt::format(fmt::runtime(f), v["value"].get<double>());
    if (v["ci95"].is_array())
      c += fmt::format(fmt::runtime(std::string(" [") + f + ", " + f + "]"),
                       v["ci95"][0].get<double>(), v["ci95"][1].get<double>());
    return c;
  };
  std::string h;
  auto row = [&](const std::string& name, const nlohmann::json& i) {
    h += "<tr><td>" + html_escape(name) + "</td>";
    for (auto [k, f] : {std::pair{"gaze_at_partner", "{:.2f}"},
                        {"gaze_angle_deg", "{:.1f}"},
                        {"nod_rate_per_min", "{:.1f}"},
                        {"listening_nod_rate_per_min", "{:.1f}"},
                        {"nods_while_listening", "{:.2f}"},
                        {"nod_recall", "{:.2f}"},
                        {"nod_recall_chance", "{:.2f}"},
                        {"phrase_end_recall", "{:.2f}"},
                        {"phrase_end_recall_chance", "{:.2f}"},
                        {"imitation", "{:.2f}"},
                        {"mirror_recall", "{:.2f}"},
                        {"mirror_recall_chance", "{:.2f}"}})
      h += "<td>" + cell(i.value(k, nlohmann::json()), f) + "</td>";
    h += "</tr>";
  };
  for (const auto& s : m["systems"]) {
    if (!s.contains("interaction")) continue;
    row(s["name"].get<std::string>(), s["interaction"]);
    if (s.contains("interaction_unrelated"))
      row(s["name"].get<std::string>() + " (unrelated pairs)", s["interaction_unrelated"]);
  }
  if (h.empty()) return h;
  return "<h3>Interaction</h3><table><tr><th>system</th><th>gaze at partner ↑</th><th>gaze "
         "angle °</th><th>nods / min</th><th>nods / listening min</th><th>nods while listening "
         "↑</th><th>nod recall ↑</th><th>by chance</th><th>phrase-end recall ↑</th><th>by "
         "chance</th><th>imitation ↑</th><th>mirror recall ↑</th><th>by chance</th></tr>" +
         h +
         "</table><p class=note>On listening frames (the partner talks, the person does not): "
         "the share whose head faces within 20° of the partner's head, and the mean angle. Nods: "
         "head-pitch dips at 1-3 Hz, the share made while the partner talks, the share of the "
         "corpus's nod events nodded at and of the partner's phrase ends nodded after, each "
         "beside what the same nods at shifted times match (chance at that rate). Imitation: the "
         "upper-body speeds correlated at the "
         "session's lag of 1-3 s. Unrelated pairs: each session's A with the next session's B "
         "(what the metrics score without interaction). eval/README.md \"Interaction\".</p>";
}

std::string paper_table_html(const nlohmann::json& t) {
  std::string h = "<table><tr>";
  for (const auto& c : t["header"]) h += "<th>" + html_escape(c.get<std::string>()) + "</th>";
  h += "</tr>";
  for (const auto& r : t["rows"]) {
    h += "<tr>";
    for (const auto& c : r) h += "<td>" + html_escape(c.get<std::string>()) + "</td>";
    h += "</tr>";
  }
  return h + "</table><p class=note>From <code>" + html_escape(t.value("command", std::string())) +
         "</code>: every row generates the test split as <code>generate --split test</code> "
         "does and evaluates it; 95% intervals in brackets.</p>";
}

}  // namespace sa::exp
