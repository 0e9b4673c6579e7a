// Tables of the HTML report drawn from evaluate's and sweep's JSON: the interaction metrics and
// the per-session kinematics of a metrics.json, and a sweep's paper_table.json
// (experiments/report.h).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace sa::exp {

// Text with <, >, & and " escaped for HTML.
std::string html_escape(const std::string& text);

// The interaction table of a metrics.json (eval/interaction.h): "" when no system has one.
std::string interaction_table_html(const nlohmann::json& metrics);

// Each test session's speed, acceleration and jerk per system, × that session's real motion
// (metrics.json's kinematics.by_session): "" when no system has them.
std::string session_table_html(const nlohmann::json& metrics);

// A sweep's paper table ({"header", "rows", "command"}), with the command that made it.
std::string paper_table_html(const nlohmann::json& table);

}  // namespace sa::exp
