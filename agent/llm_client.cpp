#include "agent/llm_client.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <thread>

#include "agent/http.h"
#include "agent/json_schema.h"
#include "core/base64.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"
#include "core/log.h"

namespace sa::agent {
namespace {

bool retryable(const HttpResponse& r) {
  return r.status == 0 || r.status == 429 || r.status >= 500;
}

}  // namespace

double seconds_left(std::chrono::steady_clock::time_point deadline) {
  if (deadline == std::chrono::steady_clock::time_point::max())
    return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
}

std::string unfence(std::string s) {
  auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || s.compare(first, 3, "```") != 0) return s;
  auto open = s.find('\n', first);
  auto close = s.rfind("```");
  if (open == std::string::npos || close <= open) return s;
  return s.substr(open + 1, close - open - 1);
}

void parse_chat_completion(const std::string& body, ChatReply& reply) {
  auto j = nlohmann::json::parse(body);
  const auto& choice = j.at("choices").at(0);
  const auto& message = choice.at("message");
  if (message.contains("refusal") && message["refusal"].is_string())
    throw std::runtime_error("refused: " + message["refusal"].get<std::string>());
  reply.content = message.at("content").get<std::string>();
  auto finish = choice.find("finish_reason");
  reply.cut = finish != choice.end() && finish->is_string() && *finish == "length";
  if (j.contains("usage") && j["usage"].is_object()) {
    // Servers send null or leave counts out (llama.cpp, proxies): those count as 0.
    const auto& u = j["usage"];
    auto count = [&u](const char* key) {
      auto it = u.find(key);
      if (it == u.end() || !it->is_number()) return 0;
      double v = it->get<double>();
      return v >= 0 && v < 1e9 ? static_cast<int>(v) : 0;
    };
    reply.prompt_tokens = count("prompt_tokens");
    reply.completion_tokens = count("completion_tokens");
  }
}

OpenAiChat::OpenAiChat(const AgentConfig& config, std::function<void(double)> sleep)
    : config_(config), sleep_(std::move(sleep)) {
  if (const char* key = std::getenv(config.api_key_env.c_str())) api_key_ = key;
  if (!sleep_) {
    sleep_ = [](double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); };
  }
}

nlohmann::json OpenAiChat::body(const LlmRequest& request, const std::string& model) const {
  nlohmann::json messages = nlohmann::json::array();
  for (const ChatMessage& m : request.messages) {
    if (m.image_png.empty()) {
      messages.push_back({{"role", m.role}, {"content", m.text}});
    } else {
      messages.push_back(
          {{"role", m.role},
           {"content",
            {{{"type", "text"}, {"text", m.text}},
             {{"type", "image_url"},
              {"image_url", {{"url", "data:image/png;base64," + base64(m.image_png)}}}}}}});
    }
  }
  return {{"model", model},
          {"messages", messages},
          {"temperature", config_.temperature},
          {"max_tokens", config_.max_tokens},
          {"response_format",
           {{"type", "json_schema"},
            {"json_schema",
             {{"name", request.module}, {"strict", true}, {"schema", request.schema}}}}}};
}

ChatReply OpenAiChat::chat(const LlmRequest& request, const std::string& model) {
  std::string url = config_.base_url;
  while (!url.empty() && url.back() == '/') url.pop_back();
  url += "/chat/completions";
  std::vector<std::string> headers;
  if (!api_key_.empty()) headers.push_back("Authorization: Bearer " + api_key_);
  const std::string payload = body(request, model).dump();
  thread_local std::mt19937 jitter(12345);
  ChatReply reply;
  for (int attempt = 0;; ++attempt) {
    const double left = seconds_left(request.deadline);
    if (left <= 0) {
      reply.error = fmt::format("{}: the round's LLM budget ({} s) is spent after {} tries", url,
                                config_.round_budget_s, attempt);
      return reply;
    }
    reply.attempts = attempt + 1;
    const double timeout = std::min(config_.timeout_s, left);
    HttpResponse r = http_post_json(
        url, payload, headers, HttpOptions{timeout, std::min(config_.connect_timeout_s, timeout)});
    if (r.status == 200) {
      try {
        parse_chat_completion(r.body, reply);
        reply.ok = true;
      } catch (const std::exception& e) {
        reply.error = fmt::format("{}: the reply is not a chat completion ({})", url, e.what());
      }
      return reply;
    }
    std::string what =
        r.status == 0 ? (r.timed_out ? "timed out" : r.error) : fmt::format("HTTP {}", r.status);
    if (!retryable(r) || attempt >= config_.max_retries) {
      reply.error = fmt::format("{}: {} after {} tries", url, what, attempt + 1);
      return reply;
    }
    double wait = -1;
    if (r.headers.count("retry-after")) wait = parse_retry_after(r.headers["retry-after"]);
    if (wait < 0) {
      double backoff = std::min(config_.retry_max_s, config_.retry_base_s * std::pow(2.0, attempt));
      wait = backoff * std::uniform_real_distribution<double>(0.5, 1.0)(jitter);
    }
    wait = std::min(wait, std::max(0.0, seconds_left(request.deadline)));
    log::warn("{}: {}: {}; retrying in {:.2f} s ({}/{})", request.module, url, what, wait,
              attempt + 1, config_.max_retries);
    sleep_(wait);
  }
}

MockChat::MockChat(const std::string& path) : path_(path) {
  nlohmann::json j = read_json_file(path);
  if (!j.contains("replies") || !j["replies"].is_object())
    throw InputError(fmt::format("{}: replies: expected an object of module -> list", path));
  for (const auto& [module, list] : j["replies"].items()) {
    if (!list.is_array() || list.empty())
      throw InputError(fmt::format("{}: replies.{}: expected a non-empty list", path, module));
    for (const auto& item : list)
      replies_[module].push_back(item.is_string() ? item.get<std::string>() : item.dump());
  }
}

ChatReply MockChat::chat(const LlmRequest& request, const std::string&) {
  std::lock_guard<std::mutex> lock(mutex_);
  ChatReply reply;
  reply.attempts = 1;
  auto it = replies_.find(request.module);
  if (it == replies_.end()) {
    reply.error = fmt::format("{}: no scripted reply for module '{}'", path_, request.module);
    return reply;
  }
  size_t& i = next_[request.module];
  reply.content = it->second[std::min(i, it->second.size() - 1)];
  ++i;
  reply.ok = true;
  return reply;
}

LlmClient::LlmClient(std::unique_ptr<ChatBackend> backend, std::string model, double temperature,
                     std::string cache_dir)
    : backend_(std::move(backend)),
      model_(std::move(model)),
      temperature_(temperature),
      cache_dir_(std::move(cache_dir)) {}

std::string LlmClient::cache_key(const LlmRequest& request, const std::string& model) const {
  nlohmann::json messages = nlohmann::json::array();
  for (const ChatMessage& m : request.messages)
    messages.push_back({m.role, m.text, sha256_hex(m.image_png)});
  nlohmann::json key = {{"backend", backend_->name()},
                        {"model", model},
                        {"messages", messages},
                        {"schema", request.schema},
                        {"temperature", temperature_}};
  return sha256_hex(key.dump());
}

LlmResult LlmClient::ask(const LlmRequest& request) {
  const std::string model = request.model.empty() ? model_ : request.model;
  const std::string key = cache_key(request, model);
  const std::string cache_file = cache_dir_.empty() ? "" : cache_dir_ + "/" + key + ".json";
  auto count = [&](const std::function<void(LlmUsage&)>& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f(usage_[request.module]);
  };
  LlmResult result;
  if (!cache_file.empty() && std::filesystem::is_regular_file(cache_file)) {
    try {
      auto j = nlohmann::json::parse(read_file(cache_file));
      result.value = j.at("reply");
      result.ok = result.from_cache = true;
      count([](LlmUsage& u) { ++u.calls, ++u.cache_hits; });
      return result;
    } catch (const std::exception& e) {
      log::warn("{}: unreadable cache entry ({}); asking again", cache_file, e.what());
    }
  }
  LlmRequest current = request;
  for (int round = 0; round < 2; ++round) {
    ChatReply reply = backend_->chat(current, model);
    count([&](LlmUsage& u) {
      ++u.calls;
      u.prompt_tokens += reply.prompt_tokens;
      u.completion_tokens += reply.completion_tokens;
      u.reasks += round;
    });
    log::debug("{}: {} prompt + {} completion tokens, {} tries", request.module,
               reply.prompt_tokens, reply.completion_tokens, reply.attempts);
    if (!reply.ok) {
      result.error = reply.error;
      break;
    }
    std::string problem;
    if (reply.cut) {
      problem = "the reply was cut at the token limit (agent.max_tokens)";
    } else {
      try {
        result.value = nlohmann::json::parse(unfence(reply.content));
        problem = validate_json(result.value, request.schema);
      } catch (const nlohmann::json::exception& e) {
        problem = std::string("not valid JSON: ") + e.what();
      }
    }
    if (problem.empty()) {
      result.ok = true;
      if (!cache_file.empty()) {
        nlohmann::json entry = {
            {"module", request.module}, {"model", model}, {"reply", result.value}};
        write_file_atomic(cache_file, entry.dump(2) + "\n");
      }
      return result;
    }
    result.error = problem;
    if (round == 0 && seconds_left(request.deadline) <= 0) break;
    if (round == 0) {
      log::warn("{}: the reply does not match the schema ({}); asking once more", request.module,
                problem);
      current.messages.push_back({"assistant", reply.content, ""});
      current.messages.push_back(
          {"user",
           reply.cut ? std::string("Your reply was cut off at the length limit. Answer again with "
                                   "one shorter JSON object that matches the schema.")
                     : "Your reply did not match the required JSON schema: " + problem +
                           ". Answer again with one JSON object that matches the schema exactly.",
           ""});
    }
  }
  count([](LlmUsage& u) { ++u.failures; });
  log::warn("{}: no usable reply ({}); falling back to no adjustment", request.module,
            result.error);
  result.ok = false;
  result.value = nullptr;
  return result;
}

std::map<std::string, LlmUsage> LlmClient::usage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return usage_;
}

std::unique_ptr<LlmClient> make_llm_client(const AgentConfig& config, const std::string& run_dir) {
  std::unique_ptr<ChatBackend> backend;
  if (config.backend == "mock") {
    backend = std::make_unique<MockChat>(config.mock_file);
  } else {
    if (config.base_url.empty())
      throw ConfigError("agent.base_url: the openai backend needs an endpoint");
    backend = std::make_unique<OpenAiChat>(config);
  }
  std::string cache;
  if (config.cache) cache = config.cache_dir.empty() ? run_dir + "/llm_cache" : config.cache_dir;
  return std::make_unique<LlmClient>(std::move(backend), config.model, config.temperature, cache);
}

}  // namespace sa::agent
