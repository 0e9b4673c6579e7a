// SMPL-H and SMPL-X (data/smpl/): .npz files that numpy wrote (tests/data/smpl/make_smpl_files.py,
// the datasets' own layouts) read exactly; `bvh from-smpl` writes the models' joints with each
// local rotation the file's axis-angle; the rest skeleton from a body-model file is numpy's
// J_regressor product; `export --smpl` goes back, numpy reads it, and its BVH again stands where
// the first did; bad input is one line and exit 2 with nothing written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "data/motion/bvh.h"
#include "data/smpl/npz.h"
#include "data/smpl/smpl.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

class Smpl : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    numpy_ = test::run_shell("/usr/bin/python3 -c 'import numpy'").exit_code == 0;
    if (!numpy_) return;
    auto r = test::run_shell("/usr/bin/python3 " + std::string(SA_SOURCE_DIR) +
                             "/tests/data/smpl/make_smpl_files.py " + dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  void SetUp() override {
    if (!numpy_) SA_SKIP_WITHOUT_SETUP("needs /usr/bin/python3 with numpy (python3-numpy)");
  }
  static std::string at(const std::string& f) { return *dir_ / f; }
  static test::TempDir* dir_;
  static bool numpy_;
};
test::TempDir* Smpl::dir_ = nullptr;
bool Smpl::numpy_ = false;

TEST_F(Smpl, NumpysArraysReadAsWritten) {
  const auto a = read_npz(at("dtypes.npz"));
  EXPECT_EQ(a.at("f4").descr, "<f4");
  EXPECT_EQ(a.at("f4").values, (std::vector<double>{1.5, -2.25}));
  EXPECT_EQ(a.at("be").descr, ">f8");
  EXPECT_EQ(a.at("be").values, (std::vector<double>{3.5, 7.0}));
  EXPECT_EQ(a.at("i8").shape, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(a.at("i8").values, (std::vector<double>{1, -2, 3, 4}));
  EXPECT_EQ(a.at("b").values, (std::vector<double>{1, 0, 1}));
  ASSERT_TRUE(a.at("u").is_string());
  EXPECT_TRUE(a.at("u").shape.empty());
  EXPECT_EQ(a.at("u").strings, (std::vector<std::string>{"smplx"}));
  EXPECT_EQ(a.at("fort").values, (std::vector<double>{0, 1, 2, 3, 4, 5}));  // C order
  EXPECT_EQ(a.at("scalar").values, (std::vector<double>{30.0}));
  // An object array is refused, never unpickled: one line naming the file and the array.
  try {
    read_npz(at("pickled.npz"));
    FAIL() << "read";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pickled.npz: obj: an object array"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THROW(read_npz(at("dtypes.json")), InputError);  // not a zip
  // What this writes, numpy reads.
  write_npz(at("mine.npz"), {{"x", npy_array({2, 3}, {0, 1, 2, 3, 4, 5.5})},
                             {"s", npy_string("neutral")},
                             {"v", npy_array({3}, {1, 2, 3})},
                             {"k", npy_array({}, {30})}});
  EXPECT_FALSE(std::filesystem::exists(at("mine.npz.part")));
  auto r = test::run_shell(
      "/usr/bin/python3 -c \"import numpy as np; a = np.load('" + at("mine.npz") +
      "'); assert a['x'].shape == (2, 3) and a['x'][1, 2] == 5.5; assert str(a['s']) == "
      "'neutral'; assert a['v'].shape == (3,); assert a['k'].shape == () and a['k'] == 30; "
      "print('ok')\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// Each joint's local rotation in the BVH is the take's axis-angle: the angle between the two
// rotations under 1e-5 rad, in another rotation order too; the root at the translation plus
// the rest pelvis.
TEST_F(Smpl, FromSmplWritesTheModelsJointsWithTheTakesRotations) {
  const SmplTake take = read_smpl_take(at("beat2.npz"));
  EXPECT_EQ(take.model, SmplModel::kSmplX);
  EXPECT_EQ(take.frames, 40);
  EXPECT_EQ(take.fps, 30);
  for (const char* order : {"ZXY", "XYZ"}) {
    const std::string out = at(std::string("beat2_") + order + ".bvh");
    auto r = test::run_shell(test::cli() + " bvh from-smpl " + at("beat2.npz") + " --out " + out +
                             " --order " + order);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("smplx (beat2 layout), 40 frames at 30 fps; rest skeleton: the "
                            "neutral skeleton"),
              std::string::npos)
        << r.output;
    const Motion m = bvh_to_motion(read_bvh(out));
    ASSERT_EQ(m.joints(), 55);
    // The file lists the joints depth first; each is found by the model's name.
    double worst = 0;
    for (int j = 0; j < 55; ++j) {
      const int k = m.skeleton.find(smpl_joint_names(SmplModel::kSmplX)[j]);
      ASSERT_GE(k, 0) << smpl_joint_names(SmplModel::kSmplX)[j];
      for (int f = 0; f < m.frames; ++f)
        worst = std::max(worst, m.rot(f, k).angularDistance(axis_angle_to_quaternion(
                                    take.axis_angle[static_cast<size_t>(f) * 55 + j])));
    }
    EXPECT_LT(worst, 1e-5) << order;
    const Eigen::Vector3d pelvis = smpl_neutral_rest(SmplModel::kSmplX).joints[0];
    EXPECT_LT((m.root_positions[7] - (take.translation[7] + pelvis)).norm(), 1e-5);
  }
  // In centimetres: every offset and the root a hundred times the metres'.
  auto r = test::run_shell(test::cli() + " bvh from-smpl " + at("beat2.npz") + " --unit cm --out " +
                           at("beat2_cm.bvh"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Motion cm = bvh_to_motion(read_bvh(at("beat2_cm.bvh")));
  const Motion m = bvh_to_motion(read_bvh(at("beat2_ZXY.bvh")));
  EXPECT_LT((cm.skeleton.offsets[4] - 100 * m.skeleton.offsets[4]).norm(), 1e-4);
  EXPECT_LT((cm.root_positions[3] - 100 * m.root_positions[3]).norm(), 1e-3);
}

// The rest skeleton from a body-model file: J_regressor (v_template + shapedirs betas) as numpy
// computes it, each offset its joint less its parent's, the log naming the file.
TEST_F(Smpl, TheRestSkeletonIsTheModelFilesJointsWithTheTakesShape) {
  const std::string out = at("beat2_model.bvh");
  auto r = test::run_shell(test::cli() + " bvh from-smpl " + at("beat2.npz") + " --model " +
                           at("SMPLX_TEST.npz") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rest skeleton: " + at("SMPLX_TEST.npz") +
                          " (60 vertices, 10 of 300 shape parameters)"),
            std::string::npos)
      << r.output;
  const auto ref = nlohmann::json::parse(test::read_text(at("joints.json")));
  const Motion m = bvh_to_motion(read_bvh(out));
  const auto& parents = smpl_parents(SmplModel::kSmplX);
  EXPECT_EQ(ref["parents"].get<std::vector<int>>(), parents);
  for (int j = 1; j < 55; ++j) {
    const int k = m.skeleton.find(smpl_joint_names(SmplModel::kSmplX)[j]);
    ASSERT_GE(k, 0);
    const auto& a = ref["joints"][j];
    const auto& p = ref["joints"][parents[j]];
    const Eigen::Vector3d want(a[0].get<double>() - p[0].get<double>(),
                               a[1].get<double>() - p[1].get<double>(),
                               a[2].get<double>() - p[2].get<double>());
    EXPECT_LT((m.skeleton.offsets[k] - want).norm(), 1e-6) << j;
  }
}

// export --smpl and back: numpy reads BEAT2's layout, each pose within 1e-5 of the take's, and
// the BVH of the exported file puts every joint where the first BVH did (1e-4 m).
TEST_F(Smpl, ExportSmplRoundTripsThroughNumpyAndBack) {
  const std::string first = at("rt_first.bvh"), npz = at("rt.npz"), second = at("rt_second.bvh");
  auto r = test::run_shell(test::cli() + " bvh from-smpl " + at("beat2.npz") + " --model " +
                           at("SMPLX_TEST.npz") + " --out " + first + " && " + test::cli() +
                           " export --motion " + first + " --smpl " + npz + " --model " +
                           at("SMPLX_TEST.npz"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("smplx, 40 frames at 30 fps (beat2 layout)"), std::string::npos)
      << r.output;
  // The shape fitted to the BVH's rest joints: the take's own betas, to the BVH's rounding.
  EXPECT_NE(r.output.find("betas: 10 fitted to the BVH's rest joints"), std::string::npos)
      << r.output;
  r = test::run_shell("/usr/bin/python3 -c \"import numpy as np; a = np.load('" + npz +
                      "'); b = np.load('" + at("beat2.npz") +
                      "'); assert a['poses'].shape == (40, 165); print(np.abs(a['poses'] - "
                      "b['poses']).max()); assert float(a['mocap_frame_rate']) == 30; assert "
                      "str(a['model']) == 'smplx'; assert a['trans'].shape == (40, 3); assert "
                      "np.abs(a['betas'][:10] - b['betas'][:10]).max() < 1e-3; assert "
                      "np.abs(a['trans'] - b['trans']).max() < 1e-5\"");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(std::stod(r.output), 1e-5) << r.output;
  // Its own rest is the BVH's: from-smpl with the same model file gives the same positions.
  r = test::run_shell(test::cli() + " bvh from-smpl " + npz + " --model " + at("SMPLX_TEST.npz") +
                      " --out " + second);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(test::max_joint_distance(first, second), 1e-4);
}

// Seamless Interaction's participant file: SMPL-H from the smplh: arrays (the others ignored),
// the frames marked not valid counted in the log.
TEST_F(Smpl, ASeamlessParticipantIsSmplHWithItsInvalidFramesCounted) {
  const SmplTake take = read_smpl_take(at("seamless.npz"));
  EXPECT_EQ(take.model, SmplModel::kSmplH);
  EXPECT_EQ(take.layout, "seamless");
  EXPECT_EQ(take.frames, 30);
  EXPECT_EQ(std::count(take.valid.begin(), take.valid.end(), false), 4);
  auto r = test::run_shell(test::cli() + " bvh from-smpl " + at("seamless.npz") +
                           " --fps 30 --out " + at("seamless.bvh"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 of 30 frames are marked not valid"), std::string::npos) << r.output;
  const Motion m = bvh_to_motion(read_bvh(at("seamless.bvh")));
  EXPECT_EQ(m.joints(), 52);
  const int index2 = m.skeleton.find("left_index2");  // the model's joint 23
  ASSERT_GE(index2, 0);
  EXPECT_LT(
      m.rot(5, index2).angularDistance(axis_angle_to_quaternion(take.axis_angle[5 * 52 + 23])),
      1e-5);
  // Back to Seamless' layout.
  r = test::run_shell(test::cli() + " export --motion " + at("seamless.bvh") + " --smpl " +
                      at("seamless_back.npz") +
                      " && /usr/bin/python3 -c \"import numpy as np; a = np.load('" +
                      at("seamless_back.npz") + "'); b = np.load('" + at("seamless.npz") +
                      "'); print(max(np.abs(a[k] - b[k]).max() for k in ('smplh:body_pose', "
                      "'smplh:left_hand_pose', 'smplh:global_orient', 'smplh:translation')))\"");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(std::stod(r.output.substr(r.output.rfind('\n', r.output.size() - 2) + 1)), 1e-5)
      << r.output;
}

TEST_F(Smpl, BadInputIsOneLineExitTwoAndNothingWritten) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad_missing.npz", "bad_missing.npz: no 'trans' array"},
      {"bad_width.npz", "'poses' is 150 wide (50 joints): neither SMPL-X's 165"},
      {"bad_frames.npz", "'trans' has shape (37, 3), where 40 frames of 3 values were due"},
      {"bad_rate.npz", "'mocap_frame_rate' is not a number of frames a second (thirty)"},
      {"pickled.npz", "obj: an object array (dtype '|O'), which numpy pickles"},
      {"dtypes.npz", "neither BEAT2's layout"}};
  for (const auto& [file, message] : cases) {
    const std::string out = at(file + ".bvh");
    auto r = test::run_shell(test::cli() + " bvh from-smpl " + at(file) + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.output;
    EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << file;
  }
  // export --smpl of a BVH that is no SMPL skeleton.
  test::write_text(
      at("two.bvh"),
      "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition "
      "Zposition Zrotation Xrotation Yrotation\n\tJOINT b\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 "
      "Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.0333333\n0 0 0 0 0 0 0 0 0\n");
  auto r = test::run_shell(test::cli() + " export --motion " + at("two.bvh") + " --smpl " +
                           at("two.npz"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("2 joints: an SMPL-H skeleton has 52"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(at("two.npz")));
}

}  // namespace
}  // namespace sa
