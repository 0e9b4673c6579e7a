// metrics.md from evaluate's metrics.json: the main table (values with 95% intervals), the
// joint-group and hop-phase breakdown, the constraint errors, the interaction metrics and the
// parameters.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace sa::eval {

std::string metrics_markdown(const nlohmann::json& metrics);

}  // namespace sa::eval
