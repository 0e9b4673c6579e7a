#include "experiments/viewer_assets.h"

#include <cstdlib>
#include <filesystem>

#include "core/fs_util.h"

namespace sa::exp {

std::string viewer_dir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("SA_VIEWER_DIR"); env && *env) return env;
  return std::string(SA_SOURCE_DIR) + "/experiments/viewer";
}

std::string inline_safe(std::string text) {
  for (size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3)
    text.replace(at, 2, "<\\/");
  return text;
}

std::string viewer_scripts(const std::string& dir, const std::vector<std::string>& own,
                           std::string& why) {
  const std::string three = dir + "/node_modules/three";
  std::vector<std::string> files = {three + "/build/three.min.js",
                                    three + "/examples/js/controls/OrbitControls.js",
                                    three + "/examples/js/loaders/GLTFLoader.js"};
  for (const std::string& f : own) files.push_back(dir + "/" + f);
  for (const auto& f : files) {
    if (!std::filesystem::is_regular_file(f)) {
      why = f + " is missing (scripts/setup.sh installs three.js with npm)";
      return "";
    }
  }
  std::string h;
  for (const auto& f : files) h += "<script>\n" + inline_safe(read_file(f)) + "\n</script>";
  return h;
}

}  // namespace sa::exp
