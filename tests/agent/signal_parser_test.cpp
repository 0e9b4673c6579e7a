// The Control Signal Parser on hand-written module replies, transcripts and prompts.
#include "agent/signal_parser.h"

#include <gtest/gtest.h>

#include <cmath>

#include "agent/json_schema.h"
#include "agent/prompts.h"
#include "tests/test_utils.h"

namespace sa::agent {
namespace {

Transcript sample_transcript() {
  Transcript t;
  t.words = {{0, "So,", 2.6, 2.8},     {0, "what", 2.8, 3.0},   {0, "do", 3.0, 3.1},
             {0, "you", 3.1, 3.3},     {0, "think?", 3.3, 3.7}, {1, "Honestly,", 4.0, 4.5},
             {1, "I", 4.5, 4.6},       {1, "love", 4.6, 4.9},   {1, "it", 4.9, 5.0},
             {0, "really?", 5.3, 5.7}, {1, "love", 6.0, 6.3}};
  return t;
}

RoundView vis_a_vis_round() {
  RoundView v;
  v.round = 1;
  v.start_s = 2.5;
  v.end_s = 5.0;
  v.person[0].body = {0, 0, 0};
  v.person[1].body = {1.0, 0, M_PI};
  v.person[0].head_alpha = 0;
  v.person[1].head_alpha = M_PI;
  return v;
}

nlohmann::json parse(const char* text) { return nlohmann::json::parse(text); }

TEST(Transcript, TriggerIsTheFirstMatchAtOrAfterTheRoundStart) {
  Transcript t = sample_transcript();
  EXPECT_DOUBLE_EQ(*find_trigger(t, "love", 2.5, 5.0), 4.6);
  EXPECT_DOUBLE_EQ(*find_trigger(t, "LOVE!", 5.0, 7.5), 6.0);
  EXPECT_DOUBLE_EQ(*find_trigger(t, "do you think", 2.5, 5.0), 3.0);
  EXPECT_DOUBLE_EQ(*find_trigger(t, "think", 0, 5.0), 3.3);      // punctuation ignored
  EXPECT_DOUBLE_EQ(*find_trigger(t, "do they", 2.5, 5.0), 3.0);  // the phrase's first word
  EXPECT_FALSE(find_trigger(t, "banana", 0, 10).has_value());
  EXPECT_FALSE(find_trigger(t, "really", 2.5, 5.0).has_value());  // 5.3 s is the next round
  auto [a, b] = t.talk_time(2.5, 5.0);
  EXPECT_NEAR(a, 1.1, 1e-9);
  EXPECT_NEAR(b, 1.0, 1e-9);
  EXPECT_EQ(transcript_text(t, 2.5, 5.0),
            "A: \"So, what do you think?\" (2.6-3.7 s)\nB: \"Honestly, I love it\" (4.0-5.0 s)\n");
}

TEST(Transcript, FileErrorsNameTheEntry) {
  test::TempDir dir;
  test::write_text(dir / "t.json", R"([{"speaker":"a","word":"hi","start":0.1,"end":0.3},
    {"speaker":"c","word":"yo","start":0.4,"end":0.5}])");
  try {
    read_transcript(dir / "t.json");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), dir / "t.json" + ": [1].speaker: expected a|b, got 'c'");
  }
  test::write_text(dir / "u.json", R"([{"speaker":"a","word":"hi","start":0.5,"end":0.3}])");
  EXPECT_THROW(read_transcript(dir / "u.json"), std::exception);
  test::write_text(dir / "v.json", R"([{"speaker":"b","word":"hi","start":0.5,"end":0.6},
    {"speaker":"a","word":"oh","start":0.1,"end":0.2}])");
  Transcript t = read_transcript(dir / "v.json");
  ASSERT_EQ(t.words.size(), 2u);
  EXPECT_EQ(t.words[0].word, "oh");  // sorted by start
}

TEST(SignalParser, GazeRepliesBecomeTimedGazeSignals) {
  auto reply = parse(R"({"reasoning":"B listens.",
      "a":{"action":"none","duration":"short","trigger":""},
      "b":{"action":"look_at_partner","duration":"long","trigger":"what do"}})");
  nlohmann::json notes = nlohmann::json::array();
  auto s = parse_gaze(reply, sample_transcript(), vis_a_vis_round(), notes);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].type, SignalType::kGaze);
  EXPECT_EQ(s[0].person, 1);
  EXPECT_DOUBLE_EQ(s[0].start_s, 2.8);
  EXPECT_DOUBLE_EQ(s[0].duration_s, 2.15);
  EXPECT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[1]["trigger_found"], true);
  EXPECT_DOUBLE_EQ(gaze_seconds("medium"), 1.4);
  EXPECT_DOUBLE_EQ(gaze_seconds("short"), 0.7);
}

TEST(SignalParser, MissingTriggerFallsBackToTheRoundStart) {
  auto reply = parse(R"({"reasoning":"","synchrony":"meshing","initiator":"a","responder":"b",
      "trigger":"absolutely"})");
  nlohmann::json notes = nlohmann::json::array();
  auto s = parse_gesture(reply, sample_transcript(), vis_a_vis_round(), notes);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].type, SignalType::kNod);
  EXPECT_EQ(s[0].person, 1);
  EXPECT_DOUBLE_EQ(s[0].start_s, 2.5);
  EXPECT_DOUBLE_EQ(s[0].duration_s, kNodSeconds);
  EXPECT_EQ(notes[0]["trigger_found"], false);
}

TEST(SignalParser, MatchingBecomesImitationAndBadRolesGiveNothing) {
  auto reply = parse(R"({"reasoning":"","synchrony":"matching","initiator":"b","responder":"a",
      "trigger":"love"})");
  nlohmann::json notes = nlohmann::json::array();
  auto s = parse_gesture(reply, sample_transcript(), vis_a_vis_round(), notes);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].type, SignalType::kImitate);
  EXPECT_EQ(s[0].person, 0);
  EXPECT_DOUBLE_EQ(s[0].start_s, 4.6);
  EXPECT_DOUBLE_EQ(s[0].duration_s, kImitationSeconds);
  auto same = parse(R"({"reasoning":"","synchrony":"matching","initiator":"a","responder":"a",
      "trigger":"love"})");
  EXPECT_TRUE(parse_gesture(same, sample_transcript(), vis_a_vis_round(), notes).empty());
}

TEST(SignalParser, SpatialClockAndMovementBecomeTurnsAndSteps) {
  // B is at A's 12:00; A turns so that B ends at 11:00 (a turn of 30 degrees to the right,
  // clockwise: negative) and steps [315 deg, 20 cm] (front-left); B keeps still.
  auto reply = parse(R"({"reasoning":"","formation":"l_shaped",
      "a":{"adjust":true,"partner_direction":"front_left","partner_clock":[11,0],"move":[315,20]},
      "b":{"adjust":false,"partner_direction":"front","partner_clock":[12,0],"move":[0,0]}})");
  nlohmann::json notes = nlohmann::json::array();
  auto s = parse_spatial(reply, vis_a_vis_round(), notes);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].type, SignalType::kMove);
  EXPECT_EQ(s[0].person, 0);
  EXPECT_NEAR(s[0].turn_deg, -30.0, 1e-9);
  EXPECT_NEAR(s[0].forward_m, 0.2 * std::cos(M_PI / 4), 1e-9);
  EXPECT_NEAR(s[0].left_m, 0.2 * std::sin(M_PI / 4), 1e-9);
  EXPECT_DOUBLE_EQ(s[0].start_s, 2.5);
  // A large step is capped at 0.4 m and a turn at 90 degrees.
  auto big = parse(R"({"reasoning":"","formation":"vis_a_vis",
      "a":{"adjust":true,"partner_direction":"back","partner_clock":[6,0],"move":[0,300]},
      "b":{"adjust":false,"partner_direction":"front","partner_clock":[12,0],"move":[0,0]}})");
  auto c = parse_spatial(big, vis_a_vis_round(), notes);
  EXPECT_NEAR(c[0].forward_m, kMaxStepM, 1e-9);
  EXPECT_NEAR(std::abs(c[0].turn_deg), kMaxTurnDeg, 1e-9);
}

TEST(SignalParser, PlannerReplyBecomesTheLayout) {
  auto reply = parse(R"({"reasoning":"","formation":"l_shaped","b_from_a":"front_left",
      "a_from_b":"front_right","b_clock":[10,30],"a_clock":[1,30],"distance_class":"social",
      "distance_cm":150,"posture_a":"sit","posture_b":"stand"})");
  SceneDesign d;
  parse_scene_design(reply, d);
  EXPECT_NEAR(d.layout.theta_deg, 45, 1e-9);
  EXPECT_NEAR(d.layout.phi_deg, -45, 1e-9);
  EXPECT_DOUBLE_EQ(d.layout.distance_m, 1.2);  // 150 cm clamped into the social class
  EXPECT_EQ(d.posture[0], "sit");
  EXPECT_EQ(d.formation, "l_shaped");
}

TEST(Prompts, VariantsNestAndPlaceholdersAreFilled) {
  const std::string text =
      "=== system ===\nYou direct.\n=== user ===\nContext: {scene_context}\nRules.\n"
      "[[stepwise]]\nThink in steps.\n[[/stepwise]]\n[[full]]\nTheory.\n[[/full]]\nTask.";
  std::map<std::string, std::string> v = {{"scene_context", "a cafe"}};
  auto base = render_prompt(text, "t.md", "baseline", v);
  ASSERT_EQ(base.size(), 2u);
  EXPECT_EQ(base[0].text, "You direct.");
  EXPECT_EQ(base[1].text, "Context: a cafe\nRules.\nTask.");
  EXPECT_EQ(render_prompt(text, "t.md", "stepwise", v)[1].text,
            "Context: a cafe\nRules.\n\nThink in steps.\nTask.");
  EXPECT_EQ(render_prompt(text, "t.md", "full", v)[1].text,
            "Context: a cafe\nRules.\n\nThink in steps.\n\nTheory.\nTask.");
  try {
    render_prompt(text, "t.md", "full", {});
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), "t.md: placeholder {scene_context} has no value");
  }
}

// Every module's shipped template renders in every variant, and its schema is strict.
TEST(Prompts, ShippedTemplatesRenderAndSchemasAreStrict) {
  AgentConfig config;
  std::map<std::string, std::string> v = {{"scene_context", "SC"}, {"previous_motion", "PM"},
                                          {"transcript", "TR"},    {"visual_description", "VD"},
                                          {"proposals", "PR"},     {"layout", "LA"},
                                          {"signals", "SI"}};
  for (const char* module : {"dialogue_analyzer", "spatial_planner", "spatial_predictor",
                             "gesture_sync", "gaze_predictor", "decision_integrator",
                             "visual_descriptor", "judge_layout", "judge_behaviour"}) {
    size_t last = 0;
    for (const char* variant : {"baseline", "stepwise", "full"}) {
      config.prompt_variant = variant;
      PromptLibrary lib(config);
      LlmRequest r = lib.request(module, v);
      EXPECT_FALSE(r.messages[0].text.empty()) << module;
      EXPECT_GT(r.messages[1].text.size(), last) << module << " " << variant;
      last = r.messages[1].text.size();
      std::function<void(const nlohmann::json&)> strict = [&](const nlohmann::json& s) {
        if (s.value("type", "") != "object") return;
        EXPECT_EQ(s["additionalProperties"], false) << module;
        EXPECT_EQ(s["required"].size(), s["properties"].size()) << module;
        for (const auto& [k, sub] : s["properties"].items()) strict(sub);
      };
      strict(r.schema);
    }
  }
}

}  // namespace
}  // namespace sa::agent
