// The LLM behind every agent module: one request shape, three ways to answer it.
//   OpenAiChat  POST {base_url}/chat/completions with a strict json_schema response_format;
//               retries 429, 5xx and network errors with exponential backoff and jitter,
//               honouring Retry-After.
//   MockChat    scripted replies from a file, per module (tests, offline demos).
// LlmClient wraps either: the content-addressed reply cache, JSON-schema validation with one
// re-ask carrying the validation error, the logged fall-back (ok = false, the caller applies
// "no adjustment"), and token usage per module. Thread-safe: the Dynamic Controller's three
// predictors ask at once. Every request carries agent.max_tokens; a reply cut by it is
// re-asked once; a request's deadline (the round's LLM budget) bounds its tries and timeouts.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/config.h"

namespace sa::agent {

struct ChatMessage {
  std::string role;  // system | user | assistant
  std::string text;
  std::string image_png;  // raw PNG bytes for a vision request (user messages only)
};

struct LlmRequest {
  std::string module;  // e.g. "gaze_predictor": usage, mock replies and logs are per module
  std::vector<ChatMessage> messages;
  nlohmann::json schema;  // the module's JSON schema (agent/prompts.h)
  std::string model;      // empty: the configured model
  // No try starts after it and none outlasts it (agent.round_budget_s); max(): none.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

// Seconds left before `deadline` (infinity for none; <= 0 once it has passed).
double seconds_left(std::chrono::steady_clock::time_point deadline);

struct ChatReply {
  bool ok = false;      // false: no usable HTTP reply after the retries (`error` says why)
  std::string content;  // the assistant message's text (should be the JSON object)
  std::string error;
  int prompt_tokens = 0, completion_tokens = 0;
  int attempts = 0;
  bool cut = false;  // the server stopped at max_tokens (finish_reason "length")
};

// Reads an OpenAI chat completion body into `reply` (content, token counts, finish reason);
// throws std::runtime_error or nlohmann::json::exception when it is not one.
void parse_chat_completion(const std::string& body, ChatReply& reply);
// Strips a ```json fence some servers wrap around the object.
std::string unfence(std::string s);

class ChatBackend {
 public:
  virtual ~ChatBackend() = default;
  virtual ChatReply chat(const LlmRequest& request, const std::string& model) = 0;
  virtual std::string name() const = 0;
};

class OpenAiChat : public ChatBackend {
 public:
  // `sleep` waits between tries (tests record it instead of waiting).
  explicit OpenAiChat(const AgentConfig& config, std::function<void(double)> sleep = {});
  ChatReply chat(const LlmRequest& request, const std::string& model) override;
  std::string name() const override { return "openai"; }
  // The request body (public for tests): model, messages, temperature, response_format.
  nlohmann::json body(const LlmRequest& request, const std::string& model) const;

 private:
  AgentConfig config_;
  std::string api_key_;
  std::function<void(double)> sleep_;
};

class MockChat : public ChatBackend {
 public:
  // `path`: {"replies": {"<module>": [reply, ...]}}; a reply is a JSON object (sent as its
  // text) or a string (sent verbatim, e.g. to script malformed JSON). Each module's list is
  // answered in order; its last reply repeats.
  explicit MockChat(const std::string& path);
  ChatReply chat(const LlmRequest& request, const std::string& model) override;
  std::string name() const override { return "mock"; }

 private:
  std::string path_;
  std::map<std::string, std::vector<std::string>> replies_;
  std::map<std::string, size_t> next_;
  std::mutex mutex_;
};

struct LlmResult {
  bool ok = false;  // false: the caller falls back to "no adjustment"
  nlohmann::json value;
  bool from_cache = false;
  std::string error;
};

struct LlmUsage {
  int calls = 0, cache_hits = 0, failures = 0, reasks = 0;
  long prompt_tokens = 0, completion_tokens = 0;
};

class LlmClient {
 public:
  // cache_dir empty: no cache.
  LlmClient(std::unique_ptr<ChatBackend> backend, std::string model, double temperature,
            std::string cache_dir);
  LlmResult ask(const LlmRequest& request);
  std::map<std::string, LlmUsage> usage() const;
  std::string backend_name() const { return backend_->name(); }
  const std::string& model() const { return model_; }
  // The cache key: SHA-256 of model, messages, schema and temperature.
  std::string cache_key(const LlmRequest& request, const std::string& model) const;

 private:
  std::unique_ptr<ChatBackend> backend_;
  std::string model_;
  double temperature_;
  std::string cache_dir_;
  mutable std::mutex mutex_;
  std::map<std::string, LlmUsage> usage_;
};

// The client a config asks for (openai or mock); throws ConfigError when it cannot be made.
std::unique_ptr<LlmClient> make_llm_client(const AgentConfig& config, const std::string& run_dir);

}  // namespace sa::agent
