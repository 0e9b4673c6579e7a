#include <gtest/gtest.h>

#include "core/errors.h"
#include "data/motion/bvh.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

// The InputError message of parsing `text` ("" when it parses).
std::string parse_error(const std::string& text) {
  try {
    parse_bvh(text, "f.bvh");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BvhParser, ReadsHierarchyChannelsAndFrames) {
  Bvh bvh = parse_bvh(test::make_bvh_text("ZXY", 12, 120));
  ASSERT_EQ(bvh.joints.size(), 11u);
  EXPECT_EQ(bvh.joints[0].name, "Hips");
  EXPECT_EQ(bvh.joints[0].channels.size(), 6u);
  EXPECT_EQ(bvh.joints[2].name, "Head");
  EXPECT_EQ(bvh.joints[2].parent, 1);
  ASSERT_TRUE(bvh.joints[2].end_site.has_value());
  EXPECT_DOUBLE_EQ(bvh.joints[2].end_site->y(), 15);
  EXPECT_EQ(bvh.channel_count, 6 + 10 * 3);
  EXPECT_EQ(bvh.frames, 12);
  EXPECT_NEAR(bvh.fps(), 120, 1e-6);
  EXPECT_EQ(bvh.joints[1].channels[0], BvhChannel::kZrot);
  EXPECT_DOUBLE_EQ(bvh.frame(0)[1], 92.0);  // Yposition at t=0: 90 + 2 cos 0
}

TEST(BvhParser, CrlfTabsExponentsAndPositionChannelsOnEveryJoint) {
  std::string text =
      "HIERARCHY\r\nROOT root\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition "
      "Zposition Zrotation Yrotation Xrotation\r\n\tJOINT child\r\n\t{\r\n\t\tOFFSET 1e-05 "
      "2.5E+01 -3\r\n\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation "
      "Xrotation\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 1 0\r\n\t\t}\r\n\t}\r\n}\r\n"
      "MOTION\r\nFrames: 2\r\nFrame Time: 0.0166667\r\n"
      "0 0 0 0 0 0\t0 25 -3 10 0 0\r\n1 2 3 4 5 6 0 25 -3 1e-3 0 0\r\n";
  Bvh bvh = parse_bvh(text);
  EXPECT_NEAR(bvh.joints[1].offset.x(), 1e-5, 1e-12);
  EXPECT_DOUBLE_EQ(bvh.joints[1].offset.y(), 25);
  EXPECT_EQ(bvh.channel_count, 12);
  EXPECT_NEAR(bvh.fps(), 60, 1e-3);
  EXPECT_DOUBLE_EQ(bvh.frame(1)[9], 1e-3);
}

TEST(BvhParser, ReadsTheRealCaptureFixture) {
  std::string path = test::shared_fixture("walk_23joints_120fps.bvh");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  Bvh bvh = read_bvh(path);
  EXPECT_EQ(bvh.joints.size(), 23u);
  EXPECT_EQ(bvh.frames, 1064);
  EXPECT_NEAR(bvh.fps(), 120, 0.01);
  EXPECT_NEAR(bvh.joints[0].offset.x(), 11.2666, 1e-9);
}

struct MalformedCase {
  const char* name;
  std::string text;
  std::string expect;  // a piece of the message
};

TEST(BvhParser, MalformedInputGivesFileLineColumn) {
  std::string good = test::make_bvh_text("XYZ", 3, 30);
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  std::string body = good.substr(0, good.size() - 1);  // without the final newline
  std::string last_dropped = body.substr(0, body.rfind(' ')) + "\n";
  std::vector<MalformedCase> cases = {
      {"truncated", good.substr(0, good.size() - 40), "values in frame 3"},
      {"truncated frames", body.substr(0, body.rfind('\n') + 1), "frame 3 of 3"},
      {"missing brace", replace("JOINT Head\n{", "JOINT Head\n"), "expected '{', found 'OFFSET'"},
      {"non-number", replace("OFFSET 0 40 0", "OFFSET 0 forty 0"),
       "expected a finite number, found 'forty'"},
      {"nan", replace("OFFSET 0 10 0", "OFFSET 0 nan 0"), "finite number, found 'nan'"},
      {"too few values", last_dropped, "36 values in frame 3, got 35"},
      {"zero frames", replace("Frames: 3", "Frames: 0"), "positive frame count, found '0'"},
      {"bad channel", replace("Zrotation", "Wrotation"), "channel name"},
      {"empty", "", "expected 'HIERARCHY', found end of file"},
      {"extra value", body + " 7\n", "end of frame 3 after 36 values"},
  };

  for (const auto& c : cases) {
    std::string msg = parse_error(c.text);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.rfind("f.bvh:", 0), 0u) << c.name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name;
  }
}

TEST(BvhParser, ErrorPositionIsLineAndColumn) {
  std::string msg = parse_error("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 x 0\n");
  EXPECT_NE(msg.find("f.bvh:4:12:"), std::string::npos) << msg;
}

}  // namespace
}  // namespace sa

namespace sa {
namespace {

// `text` with the first value of its first frame replaced by "nan".
std::string with_nan_value(std::string text) {
  size_t frame = text.find('\n', text.find("Frame Time")) + 1;
  return text.replace(frame, text.find(' ', frame) - frame, "nan");
}

TEST(BvhCli, MalformedFilesExit2WithOneLineForEveryCase) {
  test::TempDir dir;
  std::string good = test::make_bvh_text("ZXY", 3, 30);
  std::string body = good.substr(0, good.size() - 1);
  std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated.bvh", good.substr(0, good.size() / 2)},
      {"brace.bvh",
       good.substr(0, good.find("JOINT Spine")) + good.substr(good.find("JOINT Spine") + 13)},
      {"word.bvh", std::string(good).replace(good.find("OFFSET 0 10 0"), 13, "OFFSET 0 ten 0")},
      {"few.bvh", body.substr(0, body.rfind(' ')) + "\n"},
      {"zero.bvh", std::string(good).replace(good.find("Frames: 3"), 9, "Frames: 0")},
      {"nan.bvh", with_nan_value(good)},
  };
  for (const auto& [name, text] : cases) {
    test::write_text(dir / name, text);
    auto r = test::run_shell(test::cli() + " bvh info " + (dir / name));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_EQ(test::count_lines(r.output), 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find(name + ":"), std::string::npos) << r.output;
  }
  auto ok = test::run_shell(test::cli() + " bvh info " + (dir / "ok.bvh"));
  EXPECT_EQ(ok.exit_code, 2);  // missing file
  test::write_text(dir / "ok.bvh", good);
  ok = test::run_shell(test::cli() + " bvh info " + (dir / "ok.bvh"));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("\"frames\": 3"), std::string::npos) << ok.output;
}

}  // namespace
}  // namespace sa
