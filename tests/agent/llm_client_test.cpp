// The OpenAI-compatible client against a real HTTP server on 127.0.0.1.
#include "agent/llm_client.h"
#include "agent/director.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include "agent/http.h"
#include "agent/json_schema.h"
#include "core/base64.h"
#include "core/log.h"
#include "tests/agent/http_test_server.h"
#include "tests/test_utils.h"

namespace sa::agent {
namespace {

const nlohmann::json kSchema = {
    {"type", "object"},
    {"properties",
     {{"look", {{"type", "string"}, {"enum", {"partner", "away"}}}},
      {"seconds", {{"type", "number"}, {"minimum", 0}, {"maximum", 3}}}}},
    {"required", {"look", "seconds"}},
    {"additionalProperties", false}};

std::string completion(const std::string& content) {
  nlohmann::json j = {
      {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}},
      {"usage", {{"prompt_tokens", 11}, {"completion_tokens", 7}}}};
  return j.dump();
}

LlmRequest request() {
  LlmRequest r;
  r.module = "gaze_predictor";
  r.messages = {{"system", "You direct gaze.", ""}, {"user", "A speaks; B listens.", ""}};
  r.schema = kSchema;
  return r;
}

struct Fixture {
  test::TempDir dir;
  std::vector<double> sleeps;
  AgentConfig config;
  explicit Fixture(const std::string& url) {
    config.base_url = url + "/v1";
    config.model = "test-model";
    config.api_key_env = "SA_TEST_API_KEY";
    config.retry_base_s = 0.01;
    config.timeout_s = 0.5;
    config.connect_timeout_s = 0.5;
    ::setenv("SA_TEST_API_KEY", "sk-secret-4711", 1);
  }
  LlmClient client(bool cache = false) {
    auto backend = std::make_unique<OpenAiChat>(config, [this](double s) { sleeps.push_back(s); });
    return LlmClient(std::move(backend), config.model, 0.0, cache ? dir / "cache" : "");
  }
};

TEST(LlmClient, WellFormedReplyIsParsedAndRequestIsOpenAiShaped) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":2.0})")};
  });
  Fixture f(server.url());
  LlmClient client = f.client();
  LlmResult r = client.ask(request());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.value["look"], "partner");
  EXPECT_DOUBLE_EQ(r.value["seconds"].get<double>(), 2.0);
  auto reqs = server.requests();
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].method, "POST");
  EXPECT_EQ(reqs[0].path, "/v1/chat/completions");
  EXPECT_EQ(reqs[0].headers["authorization"], "Bearer sk-secret-4711");
  auto body = nlohmann::json::parse(reqs[0].body);
  EXPECT_EQ(body["model"], "test-model");
  EXPECT_EQ(body["response_format"]["type"], "json_schema");
  EXPECT_EQ(body["response_format"]["json_schema"]["strict"], true);
  EXPECT_EQ(body["response_format"]["json_schema"]["name"], "gaze_predictor");
  EXPECT_EQ(body["response_format"]["json_schema"]["schema"], kSchema);
  EXPECT_EQ(body["messages"][1]["content"], "A speaks; B listens.");
  auto usage = client.usage()["gaze_predictor"];
  EXPECT_EQ(usage.prompt_tokens, 11);
  EXPECT_EQ(usage.completion_tokens, 7);
}

// Token counts that a server sends as null or leaves out count as 0 (they ended `direct` with
// "type must be number, but is null" after its output was written).
TEST(LlmClient, NullOrMissingTokenCountsAreZero) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    nlohmann::json j = nlohmann::json::parse(completion(R"({"look":"partner","seconds":1.0})"));
    j["usage"] = n++ == 0 ? nlohmann::json{{"prompt_tokens", nullptr}, {"completion_tokens", 5}}
                          : nlohmann::json::object();
    return test::HttpReply{200, j.dump()};
  });
  Fixture f(server.url());
  LlmClient client = f.client();
  for (int i = 0; i < 2; ++i) {
    LlmResult r = client.ask(request());
    ASSERT_TRUE(r.ok) << r.error;
  }
  auto usage = client.usage()["gaze_predictor"];
  EXPECT_EQ(usage.prompt_tokens, 0);
  EXPECT_EQ(usage.completion_tokens, 5);
  // The run summary's usage table with nulls and missing counts logs without throwing.
  nlohmann::json summary = {
      {"usage", {{"gaze_predictor", {{"calls", 2}, {"prompt_tokens", nullptr}}}}}};
  EXPECT_NO_THROW(log_usage(summary));
  EXPECT_NO_THROW(log_usage(nlohmann::json::object()));
}

TEST(LlmClient, ServerErrorThenSuccessIsRetriedWithBackoff) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    if (n++ == 0) return test::HttpReply{500, R"({"error":"boom"})"};
    return test::HttpReply{200, completion(R"({"look":"away","seconds":0.5})")};
  });
  Fixture f(server.url());
  LlmClient client = f.client();
  LlmResult r = client.ask(request());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.value["look"], "away");
  EXPECT_EQ(server.requests().size(), 2u);
  ASSERT_EQ(f.sleeps.size(), 1u);
  // First backoff: base * 2^0 with jitter in [0.5, 1].
  EXPECT_GE(f.sleeps[0], 0.005);
  EXPECT_LE(f.sleeps[0], 0.01);
}

TEST(LlmClient, TooManyRequestsHonoursRetryAfter) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    if (n++ == 0) return test::HttpReply{429, R"({"error":"slow down"})", {"Retry-After: 3"}};
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":1})")};
  });
  Fixture f(server.url());
  LlmClient client = f.client();
  ASSERT_TRUE(client.ask(request()).ok);
  ASSERT_EQ(f.sleeps.size(), 1u);
  EXPECT_DOUBLE_EQ(f.sleeps[0], 3.0);
}

TEST(LlmClient, TimeoutsAreRetriedThenFallBack) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":1})"), {}, 1.5};
  });
  Fixture f(server.url());
  f.config.max_retries = 1;
  LlmClient client = f.client();
  LlmResult r = client.ask(request());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("timed out after 2 tries"), std::string::npos) << r.error;
  EXPECT_EQ(f.sleeps.size(), 1u);
  EXPECT_EQ(client.usage()["gaze_predictor"].failures, 1);
}

TEST(LlmClient, MalformedJsonIsReaskedOnceWithTheError) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    if (n++ == 0) return test::HttpReply{200, completion("{\"look\": partner")};
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":1.2})")};
  });
  Fixture f(server.url());
  LlmClient client = f.client();
  LlmResult r = client.ask(request());
  ASSERT_TRUE(r.ok) << r.error;
  auto reqs = server.requests();
  ASSERT_EQ(reqs.size(), 2u);
  auto second = nlohmann::json::parse(reqs[1].body)["messages"];
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(second[2]["role"], "assistant");
  EXPECT_NE(second[3]["content"].get<std::string>().find("not valid JSON"), std::string::npos);
  EXPECT_EQ(client.usage()["gaze_predictor"].reasks, 1);
}

TEST(LlmClient, SchemaInvalidTwiceFallsBackToNoAdjustment) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion(R"({"look":"ceiling","seconds":1})")};
  });
  Fixture f(server.url());
  LlmClient client = f.client(true);
  LlmResult r = client.ask(request());
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.value.is_null());
  EXPECT_NE(r.error.find("$.look: \"ceiling\" is not one of"), std::string::npos) << r.error;
  EXPECT_EQ(server.requests().size(), 2u);
  // Invalid replies are never cached: the next call asks again.
  client.ask(request());
  EXPECT_EQ(server.requests().size(), 4u);
}

// Every request carries agent.max_tokens; a reply the server cut at that limit
// (finish_reason "length") is re-asked once with a request for a shorter answer.
TEST(LlmClient, RequestsCarryMaxTokensAndACutReplyIsReaskedOnce) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    if (n++ == 0) {
      nlohmann::json j = nlohmann::json::parse(completion(R"({"look":"partner","seconds":1.0})"));
      j["choices"][0]["message"]["content"] =
          "{\"look\":\"partner\",\"seconds\":1.0,\"why\":\"aaaa";
      j["choices"][0]["finish_reason"] = "length";
      return test::HttpReply{200, j.dump()};
    }
    return test::HttpReply{200, completion(R"({"look":"away","seconds":0.5})")};
  });
  Fixture f(server.url());
  f.config.max_tokens = 333;
  LlmClient client = f.client();
  LlmResult r = client.ask(request());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.value["look"], "away");
  auto reqs = server.requests();
  ASSERT_EQ(reqs.size(), 2u);
  for (const auto& q : reqs) EXPECT_EQ(nlohmann::json::parse(q.body)["max_tokens"], 333);
  auto second = nlohmann::json::parse(reqs[1].body)["messages"];
  ASSERT_EQ(second.size(), 4u);
  EXPECT_NE(second[3]["content"].get<std::string>().find("cut off"), std::string::npos);
  EXPECT_EQ(client.usage()["gaze_predictor"].reasks, 1);
}

// A request's deadline (the round's LLM budget) ends its tries: no try starts after it and
// the one in flight times out at it, whatever agent.timeout_s says.
TEST(LlmClient, DeadlineBoundsTriesAndTimeouts) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":1.0})"), {}, 30.0};
  });
  Fixture f(server.url());
  f.config.timeout_s = 20;
  f.config.max_retries = 4;
  LlmClient client = f.client();
  LlmRequest req = request();
  req.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(400);
  auto t0 = std::chrono::steady_clock::now();
  LlmResult r = client.ask(req);
  double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.ok);
  EXPECT_LT(took, 2.0);
  EXPECT_GE(took, 0.35);
  EXPECT_NE(r.error.find("budget"), std::string::npos) << r.error;
}

TEST(LlmClient, CacheAnswersRepeatedCallWithoutRequest) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":2.5})")};
  });
  Fixture f(server.url());
  {
    LlmClient client = f.client(true);
    ASSERT_TRUE(client.ask(request()).ok);
  }
  LlmClient fresh = f.client(true);  // a new process would see the same files
  LlmResult r = fresh.ask(request());
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.from_cache);
  EXPECT_DOUBLE_EQ(r.value["seconds"].get<double>(), 2.5);
  EXPECT_EQ(server.requests().size(), 1u);
  EXPECT_EQ(fresh.usage()["gaze_predictor"].cache_hits, 1);
  LlmRequest other = request();
  other.messages[1].text = "B speaks; A listens.";
  EXPECT_FALSE(fresh.ask(other).from_cache);
  EXPECT_EQ(server.requests().size(), 2u);
}

TEST(LlmClient, ApiKeyNeverReachesLogsOrCache) {
  int n = 0;
  test::HttpTestServer server([&n](const test::HttpRequest&) {
    if (n++ == 0) return test::HttpReply{503, "unavailable"};
    return test::HttpReply{200, completion(R"({"look":"partner","seconds":1})")};
  });
  Fixture f(server.url());
  const std::string log_path = f.dir / "agent.log";
  log::set_level(log::Level::kDebug);
  log::set_file(log_path);
  LlmClient client = f.client(true);
  ASSERT_TRUE(client.ask(request()).ok);
  log::set_file("");
  log::set_level(log::Level::kInfo);
  std::string logged = test::read_text(log_path);
  EXPECT_NE(logged.find("HTTP 503"), std::string::npos);
  EXPECT_EQ(logged.find("sk-secret-4711"), std::string::npos);
  for (const auto& e : std::filesystem::recursive_directory_iterator(f.dir.path())) {
    if (e.is_regular_file()) {
      EXPECT_EQ(test::read_text(e.path().string()).find("sk-secret-4711"), std::string::npos)
          << e.path();
    }
  }
}

TEST(LlmClient, VisionRequestsCarryTheImageAsADataUrl) {
  AgentConfig config;
  config.base_url = "http://127.0.0.1:1/v1";
  OpenAiChat chat(config);
  LlmRequest r = request();
  r.messages[1].image_png = "PNGDATA";
  auto body = chat.body(r, "vision-model");
  EXPECT_EQ(body["model"], "vision-model");
  const auto& content = body["messages"][1]["content"];
  ASSERT_TRUE(content.is_array());
  EXPECT_EQ(content[0]["type"], "text");
  EXPECT_EQ(content[1]["image_url"]["url"], "data:image/png;base64," + base64("PNGDATA"));
}

TEST(JsonSchema, ReportsThePathOfTheFirstViolation) {
  EXPECT_EQ(validate_json(nlohmann::json::parse(R"({"look":"away","seconds":1})"), kSchema), "");
  EXPECT_EQ(validate_json(nlohmann::json::parse(R"({"look":"away"})"), kSchema),
            "$: missing the required key 'seconds'");
  EXPECT_EQ(validate_json(nlohmann::json::parse(R"({"look":"away","seconds":4})"), kSchema),
            "$.seconds: 4 is above the maximum 3");
  EXPECT_EQ(validate_json(nlohmann::json::parse(R"({"look":"away","seconds":1,"x":0})"), kSchema),
            "$.x: unexpected key");
  nlohmann::json clock = {{"type", "array"},
                          {"items", {{"type", "integer"}, {"minimum", 0}, {"maximum", 59}}},
                          {"minItems", 2},
                          {"maxItems", 2}};
  EXPECT_EQ(validate_json(nlohmann::json::parse("[10, 75]"), clock),
            "$[1]: 75 is above the maximum 59");
  EXPECT_EQ(validate_json(nlohmann::json::parse("[10]"), clock), "$: 1 items, at least 2 expected");
}

TEST(Http, RetryAfterParsesSecondsAndDates) {
  EXPECT_DOUBLE_EQ(parse_retry_after("7"), 7.0);
  EXPECT_DOUBLE_EQ(parse_retry_after("Wed, 21 Oct 2015 07:28:00 GMT"), 0.0);  // in the past
  EXPECT_DOUBLE_EQ(parse_retry_after("soon"), -1.0);
}

// libcurl reads a timeout of 0 ms as none: a deadline a fraction of a millisecond away (a
// retry just before the round's budget ends) must still time out, not wait on the server.
TEST(Http, SubMillisecondTimeoutStillTimesOut) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::HttpReply{200, completion("{}"), {}, 30.0};
  });
  auto t0 = std::chrono::steady_clock::now();
  HttpResponse r =
      http_post_json(server.url() + "/v1/chat/completions", "{}", {}, HttpOptions{0.0004, 0.0004});
  double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(r.timed_out) << r.error;
  EXPECT_LT(took, 2.0);
}

}  // namespace
}  // namespace sa::agent
