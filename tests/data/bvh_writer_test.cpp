#include <gtest/gtest.h>

#include "data/bvh.h"
#include "data/motion.h"
#include "tests/data/motion_fixtures.h"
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

}  // namespace
}  // namespace sa
