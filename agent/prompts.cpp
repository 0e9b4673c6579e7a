#include "agent/prompts.h"

#include <fmt/format.h>

#include <filesystem>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"

#ifndef SA_SOURCE_DIR
#define SA_SOURCE_DIR "."
#endif

namespace sa::agent {
namespace {

// Keeps or drops [[tag]]...[[/tag]] blocks.
std::string select_blocks(const std::string& text, const std::string& name,
                          const std::string& variant) {
  const bool keep_stepwise = variant == "stepwise" || variant == "full";
  const bool keep_full = variant == "full";
  std::string out;
  size_t at = 0;
  while (true) {
    size_t open = text.find("[[", at);
    if (open == std::string::npos) break;
    size_t close = text.find("]]", open);
    if (close == std::string::npos) throw InputError(fmt::format("{}: unclosed '[['", name));
    std::string tag = text.substr(open + 2, close - open - 2);
    if (tag != "stepwise" && tag != "full")
      throw InputError(
          fmt::format("{}: unknown block [[{}]] (expected stepwise or full)", name, tag));
    std::string end = "[[/" + tag + "]]";
    size_t stop = text.find(end, close);
    if (stop == std::string::npos)
      throw InputError(fmt::format("{}: [[{}]] is never closed", name, tag));
    out += text.substr(at, open - at);
    if ((tag == "stepwise" && keep_stepwise) || (tag == "full" && keep_full))
      out += text.substr(close + 2, stop - close - 2);
    at = stop + end.size();
    if (at < text.size() && text[at] == '\n') ++at;
  }
  return out + text.substr(at);
}

std::string fill(const std::string& text, const std::string& name,
                 const std::map<std::string, std::string>& values) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '{') {
      size_t close = text.find('}', i);
      std::string key = close == std::string::npos ? "" : text.substr(i + 1, close - i - 1);
      bool ident = !key.empty();
      for (char c : key) ident = ident && (std::islower(static_cast<unsigned char>(c)) || c == '_');
      if (ident) {
        auto it = values.find(key);
        if (it == values.end())
          throw InputError(fmt::format("{}: placeholder {{{}}} has no value", name, key));
        out += it->second;
        i = close;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

std::string prompts_dir(const AgentConfig& config) {
  return config.prompts_dir.empty() ? std::string(SA_SOURCE_DIR) + "/prompts" : config.prompts_dir;
}

std::string prompt_variant(const AgentConfig& config, const std::string& module) {
  auto it = config.module_variants.find(module);
  return it != config.module_variants.end() ? it->second : config.prompt_variant;
}

std::vector<ChatMessage> render_prompt(const std::string& text, const std::string& name,
                                       const std::string& variant,
                                       const std::map<std::string, std::string>& values) {
  std::string body = fill(select_blocks(text, name, variant), name, values);
  const std::string sys = "=== system ===", user = "=== user ===";
  size_t s = body.find(sys), u = body.find(user);
  if (s == std::string::npos || u == std::string::npos || u < s)
    throw InputError(fmt::format("{}: needs a '{}' part followed by a '{}' part", name, sys, user));
  return {{"system", trim(body.substr(s + sys.size(), u - s - sys.size())), ""},
          {"user", trim(body.substr(u + user.size())), ""}};
}

PromptLibrary::PromptLibrary(const AgentConfig& config)
    : config_(config), dir_(prompts_dir(config)) {
  if (!std::filesystem::is_directory(dir_))
    throw InputError(fmt::format("{}: no prompts folder (agent.prompts_dir)", dir_));
}

const nlohmann::json& PromptLibrary::schema(const std::string& module) const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  auto it = schemas_.find(module);
  if (it != schemas_.end()) return it->second;
  const std::string path = dir_ + "/schemas/" + module + ".json";
  return schemas_[module] = read_json_file(path);
}

LlmRequest PromptLibrary::request(const std::string& module,
                                  const std::map<std::string, std::string>& values) const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const std::string path = dir_ + "/" + module + ".md";
  auto it = templates_.find(module);
  if (it == templates_.end()) it = templates_.emplace(module, read_file(path)).first;
  LlmRequest r;
  r.module = module;
  r.messages = render_prompt(it->second, path, variant(module), values);
  r.schema = schema(module);
  return r;
}

}  // namespace sa::agent
