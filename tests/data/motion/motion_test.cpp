#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"
#include "data/motion/features.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/motion/motion_state.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

TEST(Features, LayoutIsExpMapsThenRootPositionThenVelocity) {
  Motion m = test::make_motion("ZXY", 10, 30);
  scale_motion(m, 0.01);
  FeatureMatrix f = motion_to_features(m);
  ASSERT_EQ(f.cols(), 3 * 11 + 6);
  ASSERT_EQ(f.rows(), 10);
  Eigen::Vector3d e = quat_log(m.rot(4, 2));
  EXPECT_NEAR(f(4, 6), e.x(), 1e-6);
  EXPECT_NEAR(f(4, 33 + 1), m.root_positions[4].y(), 1e-6);
  Eigen::Vector3d vel = m.root_positions[4] - m.root_positions[3];
  EXPECT_NEAR(f(4, 36 + 2), vel.z(), 1e-6);
  EXPECT_FLOAT_EQ(f(0, 36), 0.0f);  // no previous frame: zero velocity
  FeatureMatrix g = motion_to_features(m, Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(g(0, 37), m.root_positions[0].y(), 1e-6);
}

TEST(Features, FeaturesToBvhToFeaturesIsIdentity) {
  Motion m = test::make_motion("YZX", 40, 30);
  scale_motion(m, 0.01);
  FeatureMatrix f = motion_to_features(m);
  Motion decoded = features_to_motion(f, m.skeleton, 30);
  Motion back =
      bvh_to_motion(parse_bvh(format_bvh(motion_to_bvh(decoded, parse_euler_order("ZXY")))));
  FeatureMatrix f2 = motion_to_features(back);
  EXPECT_LT((f - f2).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT(test::max_position_error(m, decoded), 1e-5);
}

TEST(Mirror, FindsPairsByEveryNamingRule) {
  Skeleton s;
  for (const char* n : {"Hips", "LeftArm", "RightArm", "LHand", "RHand", "l_foot", "r_foot",
                        "knee_L", "knee_R", "toe.L", "toe.R", "odd_a", "odd_b", "Lower"}) {
    s.names.push_back(n);
    s.parents.push_back(s.names.size() == 1 ? -1 : 0);
    s.offsets.emplace_back(0, 0, 0);
    s.end_sites.emplace_back();
  }
  auto pairs = find_mirror_pairs(s, {{"odd_a", "odd_b"}});
  EXPECT_EQ(pairs.size(), 6u);
  auto has = [&](const char* l, const char* r) {
    for (auto [a, b] : pairs) {
      if (s.names[a] == l && s.names[b] == r) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("LeftArm", "RightArm"));
  EXPECT_TRUE(has("LHand", "RHand"));
  EXPECT_TRUE(has("l_foot", "r_foot"));
  EXPECT_TRUE(has("knee_L", "knee_R"));
  EXPECT_TRUE(has("toe.L", "toe.R"));
  EXPECT_TRUE(has("odd_a", "odd_b"));
}

// Side words anywhere in the name, in the naming schemes real captures and rigs use.
TEST(Mirror, FindsPairsInRealNamingSchemes) {
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"b_l_shoulder", "b_r_shoulder"},
      {"mixamorig:LeftHand", "mixamorig:RightHand"},
      {"hand.L", "hand.R"},
      {"Bip01 L Thigh", "Bip01 R Thigh"},
      {"LeftHandIndex1", "RightHandIndex1"},
      {"l_eye", "r_eye"},
      {"LArm", "RArm"},
      {"LEFT_TOE", "RIGHT_TOE"},
      {"upperarm_l", "upperarm_r"},
      {"leftEye", "rightEye"}};
  Skeleton s;
  auto add = [&](const std::string& n) {
    s.names.push_back(n);
    s.parents.push_back(s.names.size() == 1 ? -1 : 0);
    s.offsets.emplace_back(0, 0, 0);
    s.end_sites.emplace_back();
  };
  add("Hips");
  for (const auto& [l, r] : expected) add(r), add(l);  // right first: the order does not matter
  for (const char* n : {"Lower", "Leftover", "Rlink", "L5", "b_spine0"}) add(n);
  auto pairs = find_mirror_pairs(s);
  std::set<std::pair<std::string, std::string>> found;
  for (auto [l, r] : pairs) found.emplace(s.names[l], s.names[r]);
  using NamePairs = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(found, NamePairs(expected.begin(), expected.end()));
  // "L5" has a side word and no partner; the others have no side word.
  auto unpaired = unpaired_sided_joints(s, pairs);
  ASSERT_EQ(unpaired.size(), 1u);
  EXPECT_EQ(s.names[unpaired[0]], "L5");
}

// Mirroring a skeleton with moving translations (TWH-like): the translations follow their
// joints, twice is the identity and the mirrored left wrist is the reflected right wrist.
TEST(Mirror, TranslatedJointsOfATwhLikeSkeleton) {
  Motion m = bvh_to_motion(parse_bvh(test::make_twh_like_bvh_text(60, 60)));
  MirrorPlan plan = plan_mirror(m.skeleton);
  EXPECT_EQ(plan.pairs.size(), 9u);
  EXPECT_EQ(plan.axis, 0);
  Motion once = mirror_motion(m, plan), twice = mirror_motion(once, plan);
  EXPECT_LT(test::max_position_error(m, twice), 1e-9);
  ASSERT_EQ(twice.translations.size(), m.translations.size());
  for (size_t i = 0; i < m.translations.size(); ++i)
    EXPECT_LT((twice.translations[i] - m.translations[i]).norm(), 1e-12);
  auto p = world_positions(m), q = world_positions(once);
  const int left = m.skeleton.find("b_l_wrist"), right = m.skeleton.find("b_r_wrist");
  const int spine = m.skeleton.find("b_spine0"), J = m.joints();
  for (int f = 0; f < m.frames; ++f) {
    Eigen::Vector3d r = p[f * J + right];
    EXPECT_LT((q[f * J + left] - Eigen::Vector3d(-r.x(), r.y(), r.z())).norm(), 1e-9);
    Eigen::Vector3d s0 = p[f * J + spine];
    EXPECT_LT((q[f * J + spine] - Eigen::Vector3d(-s0.x(), s0.y(), s0.z())).norm(), 1e-9);
  }
}

TEST(Mirror, TwiceIsIdentityAndHandsReflect) {
  Motion m = test::make_motion("ZXY", 30, 30);
  MirrorPlan plan = plan_mirror(m.skeleton);
  EXPECT_EQ(plan.axis, 0);  // left is +X in the fixture
  Motion once = mirror_motion(m, plan);
  Motion twice = mirror_motion(once, plan);
  EXPECT_LT(test::max_position_error(m, twice), 1e-9);
  for (size_t i = 0; i < m.rotations.size(); ++i) {
    EXPECT_LT(m.rotations[i].angularDistance(twice.rotations[i]), 1e-9);
  }
  auto p = world_positions(m), q = world_positions(once);
  int left = m.skeleton.find("LeftHand"), right = m.skeleton.find("RightHand");
  const int J = m.joints();
  for (int f = 0; f < m.frames; ++f) {
    Eigen::Vector3d r = p[f * J + right];
    Eigen::Vector3d reflected(-r.x(), r.y(), r.z());
    EXPECT_LT((q[f * J + left] - reflected).norm(), 1e-9) << "frame " << f;
  }
}

TEST(Resample, From120To30KeepsPoseAtSharedInstants) {
  Motion m = test::make_motion("ZXY", 121, 120);
  Motion r = resample(m, 30);
  ASSERT_EQ(r.frames, 31);
  EXPECT_DOUBLE_EQ(r.fps, 30);
  for (int i = 0; i < r.frames; ++i) {
    for (int j = 0; j < m.joints(); ++j)
      EXPECT_LT(r.rot(i, j).angularDistance(m.rot(4 * i, j)), 1e-12);
    EXPECT_LT((r.root_positions[i] - m.root_positions[4 * i]).norm(), 1e-12);
  }
  // Between source frames: 25 -> 30 fps interpolates; frame 1 at t=1/30 lies between 0 and 1.
  Motion m25 = test::make_motion("ZXY", 26, 25);
  Motion r30 = resample(m25, 30);
  EXPECT_EQ(r30.frames, 31);
  Eigen::Vector3d expect =
      m25.root_positions[0] + (25.0 / 30.0) * (m25.root_positions[1] - m25.root_positions[0]);
  EXPECT_LT((r30.root_positions[1] - expect).norm(), 1e-12);
}

TEST(Resample, CarriesTranslationsLinearly) {
  Motion m = bvh_to_motion(parse_bvh(test::make_twh_like_bvh_text(61, 60)));
  Motion r = resample(m, 30);
  ASSERT_EQ(r.frames, 31);
  ASSERT_EQ(r.skeleton.translated, m.skeleton.translated);
  for (int i = 0; i < r.frames; ++i) {
    for (int k = 0; k < m.translated_count(); ++k)
      EXPECT_LT((r.translation(i, k) - m.translation(2 * i, k)).norm(), 1e-12);
  }
  Motion r45 = resample(m, 45);  // frame 1 at t = 1/45 s = source frame 4/3
  Eigen::Vector3d expect =
      m.translation(1, 1) + (1.0 / 3.0) * (m.translation(2, 1) - m.translation(1, 1));
  EXPECT_LT((r45.translation(1, 1) - expect).norm(), 1e-9);
}

TEST(Canonicalize, StartsAtOriginFacingPlusX) {
  Motion m = test::make_motion("ZXY", 30, 30);
  scale_motion(m, 0.01);
  Eigen::Vector3d forward = skeleton_forward(m.skeleton, plan_mirror(m.skeleton).pairs);
  EXPECT_LT((forward - Eigen::Vector3d::UnitZ()).norm(), 1e-12);  // left +X, up +Y: faces +Z
  canonicalize(m, 0, forward);
  EXPECT_NEAR(m.root_positions[0].x(), 0, 1e-12);
  EXPECT_NEAR(m.root_positions[0].z(), 0, 1e-12);
  EXPECT_NEAR(heading(m, 0, forward), 0, 1e-12);
}

TEST(MotionState, DerivedFromSpeedAndHipHeight) {
  Motion m = test::make_motion("ZXY", 60, 30);
  scale_motion(m, 0.01);
  for (int f = 0; f < m.frames; ++f) {
    for (int j = 0; j < m.joints(); ++j) m.rot(f, j) = Eigen::Quaterniond::Identity();
    double x = f < 30 ? 0.0 : 1.0 * (f - 30) / 30.0;  // still, then 1 m/s
    m.root_positions[f] = Eigen::Vector3d(x, 0.9, 0);
  }
  auto states = derive_states(m);
  EXPECT_EQ(states[5], MotionState::kStand);
  EXPECT_EQ(states[50], MotionState::kWalk);
  // Sitting: bend the legs so the hips come down toward the feet.
  Motion sit = m;
  int lu = sit.skeleton.find("LeftUpLeg"), ru = sit.skeleton.find("RightUpLeg");
  for (int f = 0; f < sit.frames; ++f) {
    sit.rot(f, lu) = sit.rot(f, ru) =
        Eigen::Quaterniond(Eigen::AngleAxisd(-1.5, Eigen::Vector3d::UnitX()));
    sit.root_positions[f] = Eigen::Vector3d(0, 0.5, 0);
  }
  EXPECT_EQ(derive_states(sit)[20], MotionState::kSit);
}

TEST(MotionState, ReadsRunLengthCsvAtAnyRate) {
  test::TempDir dir;
  test::write_text(dir / "s.csv", "frame,state\n0,stand\n120,walk\n240,sit\n");
  auto s = read_states_csv(dir / "s.csv", 60, 150, 30);
  EXPECT_EQ(s[0], MotionState::kStand);
  EXPECT_EQ(s[59], MotionState::kStand);
  EXPECT_EQ(s[60], MotionState::kWalk);
  EXPECT_EQ(s[120], MotionState::kSit);
  test::write_text(dir / "bad.csv", "frame,state\n0,stand\n5,fly\n");
  try {
    read_states_csv(dir / "bad.csv", 60, 10, 30);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fly"), std::string::npos) << e.what();
  }
}

TEST(MotionState, AStatesFileAtAnotherRateIsSuspect) {
  // Walking 1 m/s for 2 s, still for 2 s, twice (30 fps). Its states file: right, then written
  // at 30 fps but read as 60 fps (every row at half its time).
  Motion m = test::make_motion("ZXY", 240, 30);
  double x = 0;
  for (int f = 0; f < m.frames; ++f) {
    if (f > 0 && (f / 60) % 2 == 0) x += 1.0 / 30;  // frames 1-59 and 120-179 move
    m.root_positions[f] = Eigen::Vector3d(x, 0.9, 0);
  }
  test::TempDir dir;
  test::write_text(dir / "s.csv", "frame,state\n0,walk\n60,stand\n120,walk\n180,stand\n");
  const StatesAgreement right = states_agreement(m, read_states_csv(dir / "s.csv", 30, 240, 30));
  EXPECT_NEAR(right.walk_speed, 1.0, 1e-9);  // frames 1-59 and 120-179
  EXPECT_NEAR(right.stand_speed, 0.0, 1e-9);
  EXPECT_EQ(right.walk_frames, 119);
  EXPECT_FALSE(right.suspect);
  // Read at 60 fps: walk on frames 0-29 and 60-89 (29 of their 59 moving), stand on the rest
  // (90 of 180 moving).
  const StatesAgreement wrong = states_agreement(m, read_states_csv(dir / "s.csv", 60, 240, 30));
  EXPECT_NEAR(wrong.walk_speed, 29.0 / 59, 1e-9);
  EXPECT_NEAR(wrong.stand_speed, 90.0 / 180, 1e-9);
  EXPECT_TRUE(wrong.suspect);
  // Too little of either state says nothing.
  test::write_text(dir / "w.csv", "frame,state\n0,walk\n220,stand\n");
  EXPECT_FALSE(states_agreement(m, read_states_csv(dir / "w.csv", 30, 240, 30)).suspect);
}

}  // namespace
}  // namespace sa
