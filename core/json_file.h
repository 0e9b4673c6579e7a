// A JSON file read whole: InputError "PATH: not valid JSON: ..." when it does not parse (and
// read_file's when it cannot be read). The one reader of every JSON input the project takes.
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.h"
#include "core/fs_util.h"

namespace sa {

inline nlohmann::json read_json_file(const std::string& path) {
  try {
    return nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
}

}  // namespace sa
