// A validator for the JSON-schema subset the agent's module schemas use (and OpenAI's strict
// structured output accepts): type (one or a list), properties, required,
// additionalProperties: false, items, minItems/maxItems, enum, minimum/maximum, minLength.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace sa::agent {

// Empty when `value` satisfies `schema`; otherwise the first violation with its JSON path,
// e.g. "$.a.partner_clock[1]: 75 is above the maximum 59".
std::string validate_json(const nlohmann::json& value, const nlohmann::json& schema);

}  // namespace sa::agent
