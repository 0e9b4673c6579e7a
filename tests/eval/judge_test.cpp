// The LLM judge through the mock backend: a layout score, one behaviour score per round, the
// layout picture in the request; an invalid score is left out, never invented.
#include "eval/judge.h"

#include <gtest/gtest.h>

#include "agent/director.h"
#include "agent/rules_director.h"
#include "tests/test_utils.h"

namespace sa::eval {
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
  agent::Transcript t;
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

}  // namespace
}  // namespace sa::eval
