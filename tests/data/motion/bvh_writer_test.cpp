#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "data/motion/bvh.h"
#include "data/motion/motion.h"
#include "data/motion/rotations.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

TEST(BvhWriter, RawRoundTripKeepsEveryValue) {
  Bvh bvh = parse_bvh(test::make_bvh_text("YXZ", 20, 60));
  Bvh back = parse_bvh(format_bvh(bvh));
  ASSERT_EQ(back.values.size(), bvh.values.size());
  for (size_t i = 0; i < bvh.values.size(); ++i) EXPECT_NEAR(back.values[i], bvh.values[i], 1e-6);
  EXPECT_EQ(back.joints.size(), bvh.joints.size());
  EXPECT_NEAR(back.fps(), 60, 1e-4);
}

// Written in any order and read back, every joint's world position agrees within 1e-4.
TEST(BvhWriter, WorldPositionsSurviveOrderChangesAndFrameRates) {
  for (const char* src : {"ZXY", "XYZ", "ZYX", "YZX"}) {
    for (double fps : {120.0, 60.0, 30.0, 25.0}) {
      Motion m = test::make_motion(src, 15, fps);
      for (const char* dst : {"ZXY", "XZY", "ZYX"}) {
        Motion back =
            bvh_to_motion(parse_bvh(format_bvh(motion_to_bvh(m, parse_euler_order(dst)))));
        EXPECT_LT(test::max_position_error(m, back), 1e-4) << src << "->" << dst << " @" << fps;
        EXPECT_NEAR(back.fps, fps, 1e-3);
      }
    }
  }
}

TEST(BvhWriter, RealCaptureRoundTrip) {
  std::string path = test::shared_fixture("walk_23joints_120fps.bvh");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  Bvh bvh = read_bvh(path);
  Motion m = bvh_to_motion(bvh);
  test::TempDir dir;
  write_bvh(dir / "out.bvh", motion_to_bvh(m, bvh_rotation_order(bvh)));
  Motion back = bvh_to_motion(read_bvh(dir / "out.bvh"));
  EXPECT_LT(test::max_position_error(m, back), 1e-4);
}

// The largest change of any rotation channel between consecutive frames, degrees.
double max_channel_step(const Bvh& bvh) {
  double worst = 0;
  for (const BvhJoint& j : bvh.joints)
    for (size_t c = 0; c < j.channels.size(); ++c) {
      if (static_cast<int>(j.channels[c]) < 3) continue;  // positions
      for (int f = 1; f < bvh.frames; ++f)
        worst = std::max(worst, std::abs(bvh.frame(f)[j.first_channel + c] -
                                         bvh.frame(f - 1)[j.first_channel + c]));
    }
  return worst;
}

// A body turning about Y by 6 degrees a frame (past 180 twice) while a thigh pitches forward
// across 90 degrees and back (ZXY's gimbal lock, where the principal angles flip the Z and Y
// channels by 180 degrees): the written channels move as the rotations do, at most 6 degrees a
// frame, with every joint where it was; written in two pieces that continue (the stream's
// rounds), the same channels.
TEST(BvhWriter, ChannelsContinueThroughWholeTurnsAndTheGimbalLock) {
  Motion m = test::make_motion("ZXY", 120, 30);
  const int thigh = 7;  // LeftUpLeg
  for (int f = 0; f < m.frames; ++f) {
    m.rot(f, 0) =
        Eigen::Quaterniond(Eigen::AngleAxisd(6.0 * f * M_PI / 180, Eigen::Vector3d::UnitY()));
    const double pitch = (88 + 4 * std::sin(f * 0.3)) * M_PI / 180;  // 84..92 degrees
    m.rot(f, thigh) = Eigen::AngleAxisd(0.2 * std::sin(f * 0.1), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()) *
                      Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY());
  }
  const EulerOrder zxy = parse_euler_order("ZXY");
  const Bvh whole = motion_to_bvh(m, zxy);
  EXPECT_LT(max_channel_step(whole), 6.0 + 1e-6);
  // Frame 119: the root has turned 714 degrees and says so.
  EXPECT_NEAR(whole.frame(119)[5], 714, 1e-6);  // the root: Xpos Ypos Zpos Zrot Xrot Yrot
  const Motion back = bvh_to_motion(parse_bvh(format_bvh(whole)));
  EXPECT_LT(test::max_position_error(m, back), 1e-4);
  // The principal angles, as written before: 180-degree jumps.
  Bvh principal = whole;
  for (int f = 0; f < m.frames; ++f)
    for (int j = 0; j < m.joints(); ++j) {
      const Eigen::Vector3d e = matrix_to_euler(m.rot(f, j).toRotationMatrix(), zxy) * 180 / M_PI;
      for (int c = 0; c < 3; ++c)
        principal.values[static_cast<size_t>(f) * whole.channel_count +
                         whole.joints[j].first_channel + whole.joints[j].channels.size() - 3 + c] =
            e[c];
    }
  EXPECT_GT(max_channel_step(principal), 170);
  // In two pieces, continued: the same values.
  std::vector<Eigen::Vector3d> angles;
  const Bvh first = motion_to_bvh(slice_motion(m, 0, 50), zxy, &angles);
  const Bvh second = motion_to_bvh(slice_motion(m, 50, 70), zxy, &angles);
  for (int f = 0; f < 70; ++f)
    for (int c = 0; c < whole.channel_count; ++c)
      ASSERT_NEAR(second.frame(f)[c], whole.frame(50 + f)[c], 1e-9) << f << " " << c;
  for (int c = 0; c < whole.channel_count; ++c)
    EXPECT_NEAR(first.frame(49)[c], whole.frame(49)[c], 1e-9) << c;
}

double max_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double worst = a.size() == b.size() ? 0.0 : 1e30;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

// Position channels on non-root joints are motion: read as Blender reads them (an independent
// forward kinematics of the file's channels) and written back with the same channel layout.
TEST(BvhWriter, AnimatedTranslationsOnAnyJointRoundTrip) {
  Bvh bvh = parse_bvh(test::make_twh_like_bvh_text(90, 60));
  const auto truth = test::bvh_world_positions(bvh);
  Motion m = bvh_to_motion(bvh);
  ASSERT_EQ(m.skeleton.translated.size(), 2u);
  EXPECT_EQ(m.skeleton.names[m.skeleton.translated[0]], "b_root");
  EXPECT_EQ(m.skeleton.names[m.skeleton.translated[1]], "b_spine0");
  EXPECT_LT(max_distance(world_positions(m), truth), 1e-9);
  // The spine's translation moves the shoulders by centimetres: dropping it would show.
  EXPECT_GT(std::abs(m.translation(45, 1).x() - m.translation(0, 1).x()), 0.3);

  Bvh back = parse_bvh(format_bvh(motion_to_bvh(m, bvh_rotation_order(bvh))));
  EXPECT_LT(max_distance(test::bvh_world_positions(back), truth), 1e-4);
  ASSERT_EQ(back.joints.size(), bvh.joints.size());
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, bvh.joints[j].name);
    EXPECT_EQ(back.joints[j].channels, bvh.joints[j].channels) << bvh.joints[j].name;
  }
}

// The root's position channels replace its OFFSET (they are not added to it).
TEST(BvhWriter, RootPositionChannelsReplaceTheOffset) {
  Bvh bvh = parse_bvh(test::make_bvh_text("ZXY", 5, 30));
  ASSERT_NEAR(bvh.joints[0].offset.y(), 90, 1e-9);
  Motion m = bvh_to_motion(bvh);
  for (int f = 0; f < m.frames; ++f) EXPECT_NEAR(m.root_positions[f].y(), bvh.frame(f)[1], 1e-9);
  EXPECT_LT(max_distance(world_positions(m), test::bvh_world_positions(bvh)), 1e-9);
  // A partial set of position channels replaces only its axes.
  Bvh partial = parse_bvh(
      "HIERARCHY\nROOT a\n{\nOFFSET 1 2 3\nCHANNELS 4 Yposition Zrotation Xrotation Yrotation\n"
      "JOINT b\n{\nOFFSET 0 5 0\nCHANNELS 4 Xposition Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n"
      "7 0 0 0 0.5 0 0 0\n8 0 0 0 1.5 0 0 0\n");
  Motion p = bvh_to_motion(partial);
  EXPECT_TRUE(p.root_positions[1].isApprox(Eigen::Vector3d(1, 8, 3)));
  ASSERT_EQ(p.skeleton.translated.size(), 1u);
  EXPECT_TRUE(p.translation(1, 0).isApprox(Eigen::Vector3d(1.5, 5, 0)));
}

// Through the CLI: `bvh convert` keeps every joint's world position on every frame; mirrored
// twice it is the file again; the mirrored left wrist is the reflected right wrist.
TEST(BvhCli, ConvertAndMirrorKeepAnimatedTranslations) {
  test::TempDir dir;
  test::write_text(dir / "twh.bvh", test::make_twh_like_bvh_text(120, 60));
  const Bvh src = read_bvh(dir / "twh.bvh");
  const auto truth = test::bvh_world_positions(src);
  auto run = [&](const std::string& args) {
    auto r = test::run_shell(test::cli() + " bvh convert " + args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.output;
  };
  run((dir / "twh.bvh") + " " + (dir / "same.bvh"));
  const double same = max_distance(test::bvh_world_positions(read_bvh(dir / "same.bvh")), truth);
  std::printf("bvh convert: largest world-position difference %.2e cm\n", same);
  EXPECT_LT(same, 1e-4);
  run((dir / "twh.bvh") + " " + (dir / "once.bvh") + " --mirror");
  run((dir / "once.bvh") + " " + (dir / "twice.bvh") + " --mirror");
  EXPECT_LT(max_distance(test::bvh_world_positions(read_bvh(dir / "twice.bvh")), truth), 1e-4);
  const Bvh once = read_bvh(dir / "once.bvh");
  const auto mirrored = test::bvh_world_positions(once);
  int left = -1, right = -1;
  for (size_t j = 0; j < src.joints.size(); ++j) {
    if (src.joints[j].name == "b_l_wrist") left = static_cast<int>(j);
    if (src.joints[j].name == "b_r_wrist") right = static_cast<int>(j);
  }
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  const size_t J = src.joints.size();
  double worst = 0;
  for (int f = 0; f < src.frames; ++f) {
    Eigen::Vector3d r = truth[f * J + right];
    worst =
        std::max(worst, (mirrored[f * J + left] - Eigen::Vector3d(-r.x(), r.y(), r.z())).norm());
  }
  EXPECT_LT(worst, 1e-4);
  // bvh info names what translates and the pairs.
  auto info = test::run_shell(test::cli() + " bvh info " + (dir / "twh.bvh"));
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("\"translated_joints\": [\n    \"b_root\",\n    \"b_spine0\""),
            std::string::npos)
      << info.output;
  EXPECT_NE(info.output.find("\"b_l_wrist\",\n      \"b_r_wrist\""), std::string::npos)
      << info.output;
}

}  // namespace
}  // namespace sa
