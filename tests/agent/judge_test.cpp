// The LLM judge through the mock backend: a layout score, one behaviour score per round, the
// layout picture in the request; an invalid score is left out, never invented.
#include "agent/judge.h"

#include <gtest/gtest.h>

#include "agent/director.h"
#include "agent/pose_image.h"
#include "agent/rules_director.h"
#include "core/base64.h"
#include "scene/world.h"
#include "tests/agent/http_test_server.h"
#include "tests/test_utils.h"

namespace sa::agent {
namespace {

TEST(Judge, ScoresLayoutAndEveryRound) {
  test::TempDir dir;
  test::write_text(dir / "mock.json", R"({"replies": {
    "judge_layout": [{"reasoning": "friends at a cafe, angled: fits", "score": 4}],
    "judge_behaviour": [{"reasoning": "", "score": 5}, {"reasoning": "", "score": 3},
                        {"reasoning": "", "score": 9}]}})");
  Config c;
  c.run.dir = dir / "run";
  agent::RulesDirector director(c);
  Transcript t;
  t.words = {
      {0, "hey", 0.2, 0.5}, {0, "friend", 0.5, 0.9}, {1, "yeah", 5.5, 5.9}, {0, "cool", 8.0, 8.4}};
  nlohmann::json direction =
      agent::direct_conversation(director, t, 9.0, agent::RoundPlan{5.0, 2.5});
  ASSERT_EQ(direction["rounds"].size(), 3u);
  c.agent.backend = "mock";
  c.agent.mock_file = dir / "mock.json";
  c.agent.cache = false;
  auto client = agent::make_llm_client(c.agent, c.run.dir);
  agent::PromptLibrary prompts(c.agent);
  JudgeScores s = judge_direction(*client, prompts, direction);
  ASSERT_TRUE(s.layout.has_value());
  EXPECT_EQ(*s.layout, 4);
  // Round 3's "9" is outside 1-5: re-asked, still 9 (the last reply repeats), left out.
  ASSERT_EQ(s.behaviour.size(), 2u);
  EXPECT_EQ(s.behaviour[0], 5);
  EXPECT_EQ(s.behaviour[1], 3);
  EXPECT_DOUBLE_EQ(s.mean_behaviour(), 4.0);
  EXPECT_TRUE(s.record["rounds"][2].is_null());
  EXPECT_EQ(client->usage()["judge_behaviour"].failures, 1);
}

// The layout question, as an OpenAI-compatible server receives it, carries the top view of
// where the direction put the two people: the picture of that layout and no other.
TEST(Judge, TheLayoutRequestCarriesTheLayoutPicture) {
  test::HttpTestServer server([](const test::HttpRequest&) {
    return test::chat_completion({{"reasoning", ""}, {"score", 4}});
  });
  test::TempDir dir;
  Config c;
  c.run.dir = dir / "run";
  c.agent.backend = "openai";
  c.agent.base_url = server.url() + "/v1";
  c.agent.cache = false;
  const nlohmann::json direction = {
      {"layout", {{"theta_deg", 45.0}, {"phi_deg", -45.0}, {"distance_m", 0.85}}},
      {"scene", {{"formation", "l_shape"}}},
      {"rounds", nlohmann::json::array()}};
  auto client = agent::make_llm_client(c.agent, c.run.dir);
  agent::PromptLibrary prompts(c.agent);
  JudgeScores s = judge_direction(*client, prompts, direction);
  ASSERT_TRUE(s.layout.has_value());
  EXPECT_EQ(*s.layout, 4);
  auto reqs = server.requests();
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(test::requested_module(reqs[0]), "judge_layout");
  const TopView a{0, 0, 0};
  const TopView b = place_partner(a, M_PI / 4, -M_PI / 4, 0.85);
  EXPECT_EQ(test::request_image_url(reqs[0]),
            "data:image/png;base64," + base64(agent::render_layout_png(a, b)));
  // Face to face at 2 m is another picture.
  EXPECT_NE(
      test::request_image_url(reqs[0]),
      "data:image/png;base64," + base64(agent::render_layout_png(a, place_partner(a, 0, 0, 2.0))));
}

}  // namespace
}  // namespace sa::agent
