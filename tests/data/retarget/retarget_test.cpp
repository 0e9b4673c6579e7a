// Retargeting (data/retarget/): humanoid bones by name across the conventions of the field, and
// the quickstart's rig (the synthetic corpus's walking session) put on a Mixamo-named T-pose rig
// in centimetres with another rotation order, three spine joints and fingers, and on a Talking
// With Hands rig; an independent check (tests/data/retarget/check_retarget.py: its own BVH reader
// and FK) measures every mapped bone's world direction against the source's and foot skating.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/errors.h"
#include "data/retarget/humanoid.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

struct RigJoint {
  std::string name;
  std::string parent;
  double x, y, z;
  bool end = false;  // an End Site along the bone's direction
};

// A BVH of `joints` (one rest frame): 6 channels on the root, 3 rotations elsewhere, `order`.
std::string rig_bvh(const std::vector<RigJoint>& joints, const std::string& order) {
  std::string t = "HIERARCHY\n";
  std::function<void(size_t, int)> write = [&](size_t j, int depth) {
    const std::string pad(depth, '\t');
    const RigJoint& b = joints[j];
    t += pad + (b.parent.empty() ? "ROOT " : "JOINT ") + b.name + "\n" + pad + "{\n";
    t += fmt::format("{}\tOFFSET {} {} {}\n", pad, b.x, b.y, b.z);
    std::string rot;
    for (char c : order) rot += fmt::format(" {}rotation", c);
    t += pad +
         (b.parent.empty() ? "\tCHANNELS 6 Xposition Yposition Zposition" + rot
                           : "\tCHANNELS 3" + rot) +
         "\n";
    for (size_t c = 0; c < joints.size(); ++c)
      if (joints[c].parent == b.name) write(c, depth + 1);
    if (b.end)
      t += fmt::format("{}\tEnd Site\n{}\t{{\n{}\t\tOFFSET {} {} {}\n{}\t}}\n", pad, pad, pad,
                       b.x * 0.5, b.y * 0.5, b.z * 0.5, pad);
    t += pad + "}\n";
  };
  write(0, 0);
  int channels = 0;
  for (const auto& j : joints) channels += j.parent.empty() ? 6 : 3;
  t += "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
  for (int c = 0; c < channels; ++c) t += c ? " 0" : "0";
  return t + "\n";
}

// Mixamo's names, a T-pose in centimetres, three spine joints leaning, an index finger.
std::vector<RigJoint> mixamo_rig() {
  std::vector<RigJoint> j = {{"mixamorig:Hips", "", 0, 104, 0},
                             {"mixamorig:Spine", "mixamorig:Hips", 0, 9, 1},
                             {"mixamorig:Spine1", "mixamorig:Spine", 0, 11, 0.5},
                             {"mixamorig:Spine2", "mixamorig:Spine1", 0, 12, -0.5},
                             {"mixamorig:Neck", "mixamorig:Spine2", 0, 16, 1},
                             {"mixamorig:Head", "mixamorig:Neck", 0, 10, 2},
                             {"mixamorig:HeadTop_End", "mixamorig:Head", 0, 18, 0, true}};
  for (int side : {1, -1}) {
    const std::string s = side > 0 ? "mixamorig:Left" : "mixamorig:Right";
    j.push_back({s + "Shoulder", "mixamorig:Spine2", side * 6.0, 12, 0});
    j.push_back({s + "Arm", s + "Shoulder", side * 12.0, 0, 0});
    j.push_back({s + "ForeArm", s + "Arm", side * 27.0, 0, 0});
    j.push_back({s + "Hand", s + "ForeArm", side * 25.0, 0, 0});
    j.push_back({s + "HandIndex1", s + "Hand", side * 3.0, 0, 1});
    j.push_back({s + "HandIndex2", s + "HandIndex1", side * 3.0, 0, 0});
    j.push_back({s + "HandIndex3", s + "HandIndex2", side * 2.5, 0, 0, true});
    j.push_back({s + "UpLeg", "mixamorig:Hips", side * 9.0, -6, 0});
    j.push_back({s + "Leg", s + "UpLeg", 0, -46, 0.5});
    j.push_back({s + "Foot", s + "Leg", 0, -45, -1});
    j.push_back({s + "ToeBase", s + "Foot", 0, -6, 13});
    j.push_back({s + "Toe_End", s + "ToeBase", 0, 0, 6, true});
  }
  return j;
}

Skeleton skeleton_of(const std::vector<std::string>& names, const std::vector<int>& parents) {
  Skeleton s;
  s.names = names;
  s.parents = parents;
  s.offsets.assign(names.size(), Eigen::Vector3d(0, 1, 0));
  s.end_sites.assign(names.size(), std::nullopt);
  return s;
}

// One arm and one leg of each convention, under hips and a spine: the bones found by name.
TEST(Humanoid, BonesByNameInEveryConvention) {
  struct Case {
    std::vector<std::string> names;  // hips, spine, neck, head, clavicle, upper arm, forearm,
                                     // hand, thigh, shin, foot, toe (left), then right arm
  };
  const std::vector<Case> cases = {
      {{"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Neck", "mixamorig:Head",
        "mixamorig:LeftShoulder", "mixamorig:LeftArm", "mixamorig:LeftForeArm",
        "mixamorig:LeftHand", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot",
        "mixamorig:LeftToeBase", "mixamorig:RightArm"}},
      {{"pelvis", "spine_01", "neck_01", "head", "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l",
        "thigh_l", "calf_l", "foot_l", "ball_l", "upperarm_r"}},
      {{"Hips", "Spine", "Neck", "Head", "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand",
        "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToes", "RightUpperArm"}},
      {{"hips", "spine", "neck", "head", "shoulder.L", "upper_arm.L", "forearm.L", "hand.L",
        "thigh.L", "shin.L", "foot.L", "toe.L", "upper_arm.R"}},
      {{"b_root", "b_spine0", "b_neck0", "b_head", "b_l_shoulder", "b_l_arm", "b_l_forearm",
        "b_l_wrist", "b_l_upleg", "b_l_leg", "b_l_foot", "b_l_toe", "b_r_arm"}},
      {{"Bip01 Pelvis", "Bip01 Spine", "Bip01 Neck", "Bip01 Head", "Bip01 L Clavicle",
        "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand", "Bip01 L Thigh", "Bip01 L Calf",
        "Bip01 L Foot", "Bip01 L Toe0", "Bip01 R UpperArm"}},
  };
  const std::vector<std::string> bones = {
      "hips",           "",          "",           "head",      "left_shoulder", "left_upper_arm",
      "left_forearm",   "left_hand", "left_thigh", "left_shin", "left_foot",     "left_toe",
      "right_upper_arm"};
  //                 hips spine neck head clav uarm farm hand thigh shin foot toe  r-arm
  const std::vector<int> parents = {-1, 0, 1, 2, 1, 4, 5, 6, 0, 8, 9, 10, 1};
  for (const Case& c : cases) {
    // A twist helper under the forearm, as Unreal and Biped rigs have, maps to nothing.
    std::vector<std::string> names = c.names;
    std::vector<int> ps = parents;
    names.push_back(c.names[6] + "_twist");
    ps.push_back(6);
    const Humanoid h = find_humanoid(skeleton_of(names, ps), "rig.bvh");
    for (size_t i = 0; i < bones.size(); ++i) {
      if (bones[i].empty()) continue;
      EXPECT_EQ(h.at(bones[i]), static_cast<int>(i)) << c.names[0] << ": " << bones[i];
    }
    EXPECT_EQ(h.spine, std::vector<int>({1})) << c.names[0];
    EXPECT_EQ(h.neck, std::vector<int>({2})) << c.names[0];
    for (const auto& [bone, j] : h.bones) EXPECT_NE(j, 13) << c.names[0] << ": " << bone;
  }
}

TEST(Humanoid, TheMapOverridesAndAMissingArmIsOneClearError) {
  Skeleton s = skeleton_of({"root", "torso", "skull", "arm_a", "arm_b"}, {-1, 0, 1, 1, 1});
  try {
    find_humanoid(s, "odd.bvh");
    FAIL() << "no humanoid was found, and no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("odd.bvh: no humanoid found: no head, left_upper_arm, "
                                         "right_upper_arm"),
              std::string::npos)
        << e.what();
  }
  const Humanoid h = find_humanoid(
      s, "odd.bvh", {{"head", "skull"}, {"left_upper_arm", "arm_a"}, {"right_upper_arm", "arm_b"}});
  EXPECT_EQ(h.at("hips"), 0);
  EXPECT_EQ(h.at("head"), 2);
  EXPECT_EQ(h.spine, std::vector<int>({1}));
  EXPECT_THROW(find_humanoid(s, "odd.bvh", {{"left_arm", "arm_a"}}), InputError);
  EXPECT_THROW(find_humanoid(s, "odd.bvh", {{"head", "nose"}}), InputError);
}

class RetargetCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto r = test::run_shell(test::cli() + " dataset synthetic --out " + (*dir_ / "syn") +
                             " --sessions 4 --seconds 8 --seed 3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  // Session s01 walks (the corpus's pacing session): its person A is the source; s03 sits.
  static std::string source() { return *dir_ / "syn/s01_a.bvh"; }
  static std::string seated() { return *dir_ / "syn/s03_a.bvh"; }
  static test::TempDir* dir_;
};
test::TempDir* RetargetCli::dir_ = nullptr;

nlohmann::json check(const std::string& src, const std::string& out, const nlohmann::json& pairs,
                     const std::string& dir) {
  test::write_text(dir + "/pairs.json", pairs.dump());
  auto r = test::run_shell("/usr/bin/python3 " + std::string(SA_SOURCE_DIR) +
                           "/tests/data/retarget/check_retarget.py " + src + " " + out + " " + dir +
                           "/pairs.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output.substr(r.output.find('{')));
}

bool have_numpy() { return test::run_shell("/usr/bin/python3 -c 'import numpy'").exit_code == 0; }

TEST_F(RetargetCli, OntoAMixamoTPoseRigInCentimetresBonesPointAsTheSourcesDo) {
  if (!have_numpy()) SA_SKIP_WITHOUT_SETUP("needs /usr/bin/python3 with numpy (python3-numpy)");
  const std::string rig = *dir_ / "mixamo.bvh", out = *dir_ / "on_mixamo.bvh";
  test::write_text(rig, rig_bvh(mixamo_rig(), "XYZ"));
  auto r = test::run_shell(test::cli() + " retarget --motion " + source() + " --to " + rig +
                           " --out " + out + " --print-map");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s\n", r.output.c_str());
  EXPECT_NE(r.output.find("left_forearm     LeftForeArm                  mixamorig:LeftForeArm"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("spine chain: Spine, Spine1 -> mixamorig:Spine, mixamorig:Spine1, "
                          "mixamorig:Spine2"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("left_index1 (target only: mixamorig:LeftHandIndex1)"), std::string::npos)
      << r.output;
  nlohmann::json pairs;  // arrays spelled out: nested braces would read as objects
  pairs["hips"] = nlohmann::json::array({"Hips", "mixamorig:Hips"});
  pairs["feet"] =
      nlohmann::json::array({nlohmann::json::array({"LeftFoot", "mixamorig:LeftFoot"}),
                             nlohmann::json::array({"RightFoot", "mixamorig:RightFoot"})});
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side, m = "mixamorig:" + s;
    for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{{"Shoulder", "Arm"},
                                                                               {"Arm", "ForeArm"},
                                                                               {"ForeArm", "Hand"},
                                                                               {"UpLeg", "Leg"},
                                                                               {"Leg", "Foot"},
                                                                               {"Foot", "ToeBase"}})
      pairs["bones"].push_back(nlohmann::json::array({s + a, s + b, m + a, m + b}));
  }
  pairs["bones"].push_back(
      nlohmann::json::array({"Neck", "Head", "mixamorig:Neck", "mixamorig:Head"}));
  const auto c = check(source(), out, pairs, dir_->path());
  std::printf("%s\n", c.dump(1).c_str());
  for (const auto& [bone, angle] : c["max_angle_deg"].items())
    EXPECT_LE(angle.get<double>(), 2.0) << bone;
  EXPECT_LE(c["skate_target"].get<double>(), c["skate_source"].get<double>() + 0.02);
  // The output reads back in the target's order and unit, every frame there.
  r = test::run_shell(test::cli() + " bvh info " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto info = nlohmann::json::parse(r.output);
  EXPECT_EQ(info["joints"], static_cast<int>(mixamo_rig().size()));
  EXPECT_EQ(info["rotation_order"], "XYZ") << r.output;
  EXPECT_EQ(info["frames"], c["frames"][0]);
  // With the feet planted where the source's are in contact: less skating, the arms as before.
  const std::string ik = *dir_ / "on_mixamo_ik.bvh";
  r = test::run_shell(test::cli() + " retarget --motion " + source() + " --to " + rig + " --out " +
                      ik + " --foot-ik");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ci = check(source(), ik, pairs, dir_->path());
  std::printf("--foot-ik: %s\n", ci.dump(1).c_str());
  EXPECT_LT(ci["skate_target"].get<double>(), c["skate_target"].get<double>());
  EXPECT_LE(ci["max_angle_deg"]["mixamorig:LeftForeArm"].get<double>(), 2.0);
  EXPECT_NEAR(c["scale"].get<double>(), 103.0 / 0.94, 2.0);  // cm and a taller rig
  // The source's ground contact kept on the taller rig: its toes on the floor, walking, with
  // the feet planted too (the source's own lowest point: its toes' End Sites, 1 cm up).
  for (const auto* g : {&c["ground"], &ci["ground"]}) {
    EXPECT_LE((*g)["target_below_1cm"].get<double>(), 0.01) << g->dump();
    EXPECT_GE((*g)["target_min"].get<double>(), -0.01) << g->dump();
  }
  EXPECT_NE(test::read_text(out).find("ROOT mixamorig:Hips\n{\n\tOFFSET 0.000000 104.000000"),
            std::string::npos);
}

TEST_F(RetargetCli, OntoTheTalkingWithHandsRigBonesPointAsTheSourcesDo) {
  if (!have_numpy()) SA_SKIP_WITHOUT_SETUP("needs /usr/bin/python3 with numpy (python3-numpy)");
  const std::string rig = *dir_ / "twh.bvh", out = *dir_ / "on_twh.bvh";
  test::write_text(rig, test::make_twh_like_bvh_text(3, 120));
  auto r = test::run_shell(test::cli() + " retarget --motion " + source() + " --to " + rig +
                           " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json pairs;
  pairs["hips"] = nlohmann::json::array({"Hips", "b_root"});
  pairs["feet"] = nlohmann::json::array({nlohmann::json::array({"LeftFoot", "b_l_foot"}),
                                         nlohmann::json::array({"RightFoot", "b_r_foot"})});
  for (const char* side : {"l", "r"}) {
    const std::string s = side[0] == 'l' ? "Left" : "Right", t = std::string("b_") + side + "_";
    for (const auto& [a, b, ta, tb] :
         std::vector<std::array<std::string, 4>>{{"Shoulder", "Arm", "shoulder", "arm"},
                                                 {"Arm", "ForeArm", "arm", "forearm"},
                                                 {"ForeArm", "Hand", "forearm", "wrist"},
                                                 {"UpLeg", "Leg", "upleg", "leg"},
                                                 {"Leg", "Foot", "leg", "foot"},
                                                 {"Foot", "ToeBase", "foot", "toe"}})
      pairs["bones"].push_back(nlohmann::json::array({s + a, s + b, t + ta, t + tb}));
  }
  pairs["bones"].push_back(nlohmann::json::array({"Neck", "Head", "b_neck0", "b_head"}));
  const auto c = check(source(), out, pairs, dir_->path());
  std::printf("%s\n", c.dump(1).c_str());
  for (const auto& [bone, angle] : c["max_angle_deg"].items())
    EXPECT_LE(angle.get<double>(), 2.0) << bone;
  EXPECT_LE(c["skate_target"].get<double>(), c["skate_source"].get<double>() + 0.02);
  // As the capture does it: body_world on the floor, b_root carrying the hips' height; the toes
  // on the floor, walking and seated (the seated hips 40 cm lower, the root still on the floor).
  EXPECT_NEAR(c["root_height"][0].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(c["root_height"][1].get<double>(), 0.0, 1e-4);
  EXPECT_LE(c["ground"]["target_below_1cm"].get<double>(), 0.01) << c["ground"].dump();
  const std::string sat = *dir_ / "on_twh_seated.bvh", sat_old = *dir_ / "on_twh_seated_old.bvh";
  r = test::run_shell(test::cli() + " retarget --motion " + seated() + " --to " + rig + " --out " +
                      sat + " && " + test::cli() + " retarget --motion " + seated() + " --to " +
                      rig + " --no-ground --out " + sat_old);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto cs = check(seated(), sat, pairs, dir_->path());
  const auto co = check(seated(), sat_old, pairs, dir_->path());
  std::printf(
      "seated: %s\n--no-ground: %s\n", cs["ground"].dump().c_str(),
      nlohmann::json{{"ground", co["ground"]}, {"root_height", co["root_height"]}}.dump().c_str());
  EXPECT_NEAR(cs["root_height"][0].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(cs["root_height"][1].get<double>(), 0.0, 1e-4);
  EXPECT_GE(cs["ground"]["target_min"].get<double>(), -0.01) << cs["ground"].dump();
  EXPECT_LE(cs["ground"]["target_below_1cm"].get<double>(), 0.01);
  // The feet exactly as high as the source's (in its units); the hips' height alone misses.
  EXPECT_LT(cs["ground"]["clearance_gap_max"].get<double>(), 1e-4);
  EXPECT_LT(c["ground"]["clearance_gap_max"].get<double>(), 1e-4);
  EXPECT_GT(co["ground"]["clearance_gap_max"].get<double>(), 1e-3);
  // Resampled when asked (--fps), in the target's rotation order.
  const std::string at60 = *dir_ / "on_twh_60.bvh";
  r = test::run_shell(test::cli() + " retarget --motion " + source() + " --to " + rig + " --out " +
                      at60 + " --fps 60 && " + test::cli() + " bvh info " + at60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto info = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(info["rotation_order"], "ZXY");
  EXPECT_NEAR(info["fps"].get<double>(), 60, 1e-6);
  EXPECT_EQ(info["frames"].get<int>(), 2 * c["frames"][0].get<int>() - 1) << r.output;
}

TEST_F(RetargetCli, BadInputIsOneLineExitTwoAndNothingWritten) {
  const std::string out = *dir_ / "bad_out.bvh";
  test::write_text(*dir_ / "noise.bvh", "this is not a BVH file\n");
  test::write_text(
      *dir_ / "chain.bvh",
      rig_bvh({{"a", "", 0, 1, 0}, {"b", "a", 0, 1, 0}, {"c", "b", 0, 1, 0, true}}, "ZXY"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {*dir_ / "missing.bvh", "missing.bvh: no such BVH file"},
      {*dir_ / "chain.bvh", "chain.bvh: no humanoid found: no head, left_upper_arm"},
      {*dir_ / "noise.bvh", "noise.bvh"}};
  for (const auto& [target, words] : cases) {
    auto r = test::run_shell(test::cli() + " retarget --motion " + source() + " --to " + target +
                             " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << target;
  }
  auto r = test::run_shell(test::cli() + " retarget --motion " + (*dir_ / "noise.bvh") + " --to " +
                           (*dir_ / "chain.bvh") + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace sa
