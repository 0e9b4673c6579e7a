// Prompt templates and JSON schemas of the agent modules (prompts/README.md):
//   prompts/<module>.md           "=== system ===" and "=== user ===" parts; {placeholder}s
//                                 ({scene_context}, {previous_motion}, {transcript}, ...);
//                                 [[stepwise]]...[[/stepwise]] and [[full]]...[[/full]] blocks
//   prompts/schemas/<module>.json the module's reply schema (strict structured output)
// Variants (paper "Prompt of Social Agent System"): baseline = the untagged text (mapping
// rules and the task); stepwise adds the [[stepwise]] blocks (the reasoning guide); full adds
// the [[full]] blocks too (the reference theories).
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "agent/llm_client.h"
#include "core/config.h"

namespace sa::agent {

// agent.prompts_dir, or the source tree's prompts/ when empty.
std::string prompts_dir(const AgentConfig& config);
// The variant a module uses: agent.module_variants[module], else agent.prompt_variant.
std::string prompt_variant(const AgentConfig& config, const std::string& module);

// Renders `text` (named `name` in errors) for `variant` with `values`; throws InputError for
// an unknown placeholder, an unclosed block or a missing part.
std::vector<ChatMessage> render_prompt(const std::string& text, const std::string& name,
                                       const std::string& variant,
                                       const std::map<std::string, std::string>& values);

class PromptLibrary {
 public:
  explicit PromptLibrary(const AgentConfig& config);
  // The module's request with its rendered messages and schema.
  LlmRequest request(const std::string& module,
                     const std::map<std::string, std::string>& values) const;
  const nlohmann::json& schema(const std::string& module) const;
  std::string variant(const std::string& module) const { return prompt_variant(config_, module); }

 private:
  AgentConfig config_;
  std::string dir_;
  mutable std::map<std::string, std::string> templates_;
  mutable std::map<std::string, nlohmann::json> schemas_;
  mutable std::recursive_mutex mutex_;  // the predictors render at once
};

}  // namespace sa::agent
