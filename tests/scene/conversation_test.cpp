#include "scene/conversation.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

// Frames [first, first + count) of `b` as a Bvh of their own.
Bvh frames_of(const Bvh& b, int first, int count) {
  Bvh out = b;
  out.frames = count;
  out.values.assign(b.values.begin() + static_cast<ptrdiff_t>(first) * b.channel_count,
                    b.values.begin() + static_cast<ptrdiff_t>(first + count) * b.channel_count);
  return out;
}

Conversation small_conversation() {
  Conversation c;
  c.person[0] = parse_bvh(test::make_bvh_text("ZXY", 12, 30));
  c.person[1] = parse_bvh(test::make_bvh_text("XYZ", 12, 30));
  c.signals = {{"seed", 7}, {"head_axis", {0.0, 0.2, 1.0}}, {"signals", nlohmann::json::array()}};
  c.rounds = {{{"round", 0}, {"window", {0, 8}}}, {{"round", 1}, {"window", {4, 12}}}};
  return c;
}

TEST(Conversation, WritesAndReadsBackEveryPart) {
  test::TempDir dir;
  Conversation c = small_conversation();
  c.raw[0] = frames_of(c.person[1], 0, 12);
  c.raw[1] = frames_of(c.person[0], 0, 12);
  write_conversation(dir.path(), c);
  EXPECT_TRUE(fs::is_regular_file(dir / "person_a.bvh"));
  EXPECT_TRUE(fs::is_regular_file(dir / "raw/person_b.bvh"));
  EXPECT_EQ(test::count_lines(test::read_text(dir / "rounds.jsonl")), 2);

  const Conversation r = read_conversation(dir.path(), {true, true});
  for (int p = 0; p < 2; ++p) {
    ASSERT_EQ(r.person[p].frames, 12);
    ASSERT_EQ(r.person[p].values.size(), c.person[p].values.size());
    for (size_t i = 0; i < c.person[p].values.size(); ++i)
      EXPECT_NEAR(r.person[p].values[i], c.person[p].values[i], 1e-6);
    EXPECT_EQ(r.raw[p].frames, 12);
  }
  EXPECT_EQ(r.signals["seed"], 7);
  ASSERT_EQ(r.rounds.size(), 2u);
  EXPECT_EQ(r.rounds[1]["window"][0], 4);
  // The steered head axis as written.
  const auto axis = steered_head_axis(r.signals, conversation_signals_path(dir.path()));
  ASSERT_TRUE(axis.has_value());
  EXPECT_DOUBLE_EQ(axis->y(), 0.2);
  // Without raw/ asked for, none is read; without raw/ written, none is there.
  EXPECT_EQ(read_conversation(dir.path()).raw[0].frames, 0);
  test::TempDir plain;
  write_conversation(plain.path(), small_conversation());
  EXPECT_FALSE(has_raw_conversation(plain.path()));
  EXPECT_FALSE(fs::exists(plain / "raw"));
}

TEST(Conversation, MissingAndBadPartsNameTheirFile) {
  test::TempDir dir;
  try {
    read_conversation(dir.path());
    FAIL() << "no BVH pair read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(conversation_bvh_path(dir.path(), 0)), std::string::npos)
        << e.what();
  }
  // Signals and rounds are optional; an older output has no head axis.
  EXPECT_TRUE(read_conversation_signals(dir.path()).is_null());
  EXPECT_TRUE(read_conversation_rounds(dir.path()).empty());
  EXPECT_FALSE(steered_head_axis(nlohmann::json{{"seed", 0}}, "s.json").has_value());
  EXPECT_THROW(steered_head_axis(nlohmann::json{{"head_axis", {0, 0}}}, "s.json"), InputError);
  EXPECT_THROW(steered_head_axis(nlohmann::json{{"head_axis", {0, 0, 0}}}, "s.json"), InputError);
  test::write_text(dir / "rounds.jsonl", "{\"round\": 0}\n{not json\n");
  try {
    read_conversation_rounds(dir.path());
    FAIL() << "a bad record read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rounds.jsonl:2"), std::string::npos) << e.what();
  }
  test::write_text(dir / "signals.json", "{");
  EXPECT_THROW(read_conversation_signals(dir.path()), InputError);
}

TEST(Conversation, SpoolWritesWhatOneWriteWould) {
  test::TempDir whole, spooled;
  Conversation c = small_conversation();
  c.signals = nullptr;
  write_conversation(whole.path(), c);
  {
    ConversationSpool spool(spooled.path());
    for (int first : {0, 5})
      spool.add_frames(frames_of(c.person[0], first, first ? 7 : 5),
                       frames_of(c.person[1], first, first ? 7 : 5));
    for (const auto& r : c.rounds) spool.add_round(r);
    EXPECT_FALSE(fs::exists(spooled / "person_a.bvh"));  // only the hidden parts so far
    EXPECT_EQ(spool.finish(), 12);
  }
  for (const char* f : {"person_a.bvh", "person_b.bvh", "rounds.jsonl"})
    EXPECT_EQ(test::read_text(spooled / f), test::read_text(whole / f)) << f;
  EXPECT_FALSE(fs::exists(spooled / ".person_a.bvh.frames"));
  EXPECT_FALSE(fs::exists(spooled / ".rounds.jsonl.part"));
}

TEST(Conversation, SpoolWithoutFinishLeavesNothing) {
  test::TempDir dir;
  const Conversation c = small_conversation();
  {
    ConversationSpool spool(dir.path());
    spool.add_frames(c.person[0], c.person[1]);
    EXPECT_THROW(spool.add_frames(frames_of(c.person[0], 0, 3), frames_of(c.person[1], 0, 4)),
                 InputError);
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
  ConversationSpool empty(dir.path());
  EXPECT_THROW(empty.finish(), InputError);
}

}  // namespace
}  // namespace sa
