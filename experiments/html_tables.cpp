#include "experiments/html_tables.h"

#include <fmt/format.h>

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
                        {"nods_while_listening", "{:.2f}"},
                        {"nod_recall", "{:.2f}"},
                        {"imitation", "{:.2f}"}})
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
         "angle °</th><th>nods / min</th><th>nods while listening ↑</th><th>nod recall "
         "↑</th><th>imitation ↑</th></tr>" +
         h +
         "</table><p class=note>On listening frames (the partner talks, the person does not): "
         "the share whose head faces within 20° of the partner's head, and the mean angle. Nods: "
         "head-pitch dips at 1-3 Hz, the share made while the partner talks, the share of the "
         "corpus's nod events nodded at. Imitation: the upper-body speeds correlated at the "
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
