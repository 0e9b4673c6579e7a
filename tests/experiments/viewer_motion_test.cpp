// The viewer's inline motion (experiments/viewer_motion.h): where each head faces, on skeletons
// whose answer is known by hand (the browser half, the nose drawn along it against three.js's
// BVHLoader, is tests/experiments/report_browser.mjs).
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/viewer_motion.h"

namespace sa::exp {
namespace {

// Hips, Spine, Head (with an End Site), LeftArm and RightArm at `left` and -`left`.
Motion rig(const Eigen::Vector3d& left) {
  Motion m;
  m.skeleton.names = {"Hips", "Spine", "Head", "LeftArm", "RightArm"};
  m.skeleton.parents = {-1, 0, 1, 1, 1};
  m.skeleton.offsets = {{0, 1, 0}, {0, 0.3, 0}, {0, 0.3, 0}, 0.2 * left, -0.2 * left};
  m.skeleton.end_sites = {std::nullopt, std::nullopt, Eigen::Vector3d(0, 0.2, 0), std::nullopt,
                          std::nullopt};
  m.frames = 2;
  m.rotations.assign(2 * 5, Eigen::Quaterniond::Identity());
  m.root_positions.assign(2, Eigen::Vector3d(0, 1, 0));
  return m;
}

TEST(ViewerMotion, TellsWhichJointIsTheHeadAndWhereTheBodyFacesAtRest) {
  // Left at +X: forward = left × up = +Z (the BVH convention). The joints list interleaves End
  // Sites: Hips 0, Spine 1, Head 2, Head_end 3, LeftArm 4, RightArm 5.
  nlohmann::json j = viewer_motion(rig({1, 0, 0}));
  EXPECT_EQ(j["head"], 2);
  EXPECT_EQ(j["joints"][3]["name"], "Head_end");
  EXPECT_EQ(j["forward"], nlohmann::json({0.0, 0.0, 1.0}));
  // Left at -Z: forward = (-Z) × Y = +X.
  j = viewer_motion(rig({0, 0, -1}));
  EXPECT_NEAR(j["forward"][0].get<double>(), 1, 1e-12);
  EXPECT_NEAR(j["forward"][1].get<double>(), 0, 1e-12);
  EXPECT_NEAR(j["forward"][2].get<double>(), 0, 1e-12);
}

TEST(ViewerMotion, DrawsTheHeadAlongTheAxisItIsGiven) {
  // The generator's head axis (data/motion/head_axis.h), unit length, replaces the rest forward.
  nlohmann::json j = viewer_motion(rig({1, 0, 0}), Eigen::Vector3d(0, -1, 1));
  EXPECT_NEAR(j["forward"][0].get<double>(), 0, 1e-12);
  EXPECT_NEAR(j["forward"][1].get<double>(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(j["forward"][2].get<double>(), std::sqrt(0.5), 1e-12);
}

}  // namespace
}  // namespace sa::exp
