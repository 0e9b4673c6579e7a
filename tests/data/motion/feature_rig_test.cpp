// Skeletons whose top joint is not the body (Talking With Hands / GENEA 2023): the features'
// root, folded and unfolded, translation columns, and the whole path through the CLI.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "core/config.h"
#include "core/errors.h"
#include "data/dataset/clip_store.h"
#include "data/motion/feature_rig.h"
#include "data/motion/features.h"
#include "data/motion/fk_torch.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

Motion twh_motion(int frames = 90, double phase = 0, bool capture_noise = false) {
  Motion m =
      bvh_to_motion(parse_bvh(test::make_twh_like_bvh_text(frames, 60, phase, capture_noise)));
  scale_motion(m, 0.01);
  return m;
}

FeatureRig auto_rig(const Motion& m) {
  RigSurvey survey;
  survey.add(m);
  return make_feature_rig(m.skeleton, survey, "auto", "data.root_joint");
}

TEST(FeatureRig, AutoRootIsTheJointThatTurnsAndUnfoldingGivesTheSourceBack) {
  Motion m = twh_motion();
  FeatureRig rig = auto_rig(m);
  EXPECT_EQ(m.skeleton.names[rig.root], "b_root");
  ASSERT_EQ(rig.skeleton.size(), m.joints() - 1);  // body_world folded into b_root
  EXPECT_EQ(rig.skeleton.names[0], "b_root");
  ASSERT_EQ(rig.skeleton.translated.size(), 1u);
  EXPECT_EQ(rig.skeleton.names[rig.skeleton.translated[0]], "b_spine0");
  EXPECT_EQ(feature_dim(rig.skeleton), 3 * 23 + 6 + 3);

  Motion folded = fold_motion(m, rig);
  // The features' root moves with the body: the horizontal travel and the height together.
  auto src = world_positions(m), fw = world_positions(folded);
  const int J = m.joints(), F = folded.joints();
  for (int f = 0; f < m.frames; ++f) {
    EXPECT_LT((folded.root_positions[f] - src[f * J + 1]).norm(), 1e-12);
    for (int i = 0; i < F; ++i)
      EXPECT_LT((fw[f * F + i] - src[f * J + rig.joints[i]]).norm(), 1e-9);
  }
  // Through the features (floats) and back onto the source hierarchy.
  Motion decoded = features_to_motion(motion_to_features(folded), rig.skeleton, m.fps);
  Motion back = unfold_motion(decoded, rig);
  EXPECT_LT(test::max_position_error(m, back), 1e-5);  // metres
  // The travel sits on body_world (no height, no rotation), height and turning on b_root.
  for (int f = 0; f < back.frames; ++f) {
    EXPECT_NEAR(back.root_positions[f].y(), 0.0, 1e-12);
    EXPECT_LT(back.rot(f, 0).angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  }
  const int slot = back.translation_slots()[1];
  ASSERT_GE(slot, 0);
  EXPECT_NEAR(back.translation(30, slot).y(), m.translation(30, 0).y(), 1e-5);
  EXPECT_NEAR(back.translation(30, slot).x(), 0.0, 1e-12);
}

// A real capture's noise is not motion: body_world's 0.0023° jitter does not make it the
// root, b_spine1's 0.5 mm jitter does not make it a translated joint (its mean is its offset).
TEST(FeatureRig, CaptureNoiseNeitherTurnsNorTranslates) {
  Motion m = twh_motion(300, 0, true);
  ASSERT_EQ(m.translated_count(), 3);  // the file: b_root, b_spine0 and b_spine1 vary
  RigSurvey survey;
  survey.add(m);
  EXPECT_LT(survey.rotation_range_deg[0], 0.01);
  EXPECT_GT(survey.rotation_range_deg[0], 0.0);
  std::string why;
  FeatureRig rig = make_feature_rig(m.skeleton, survey, "auto", "data.root_joint", &why);
  EXPECT_EQ(m.skeleton.names[rig.root], "b_root");
  EXPECT_NE(why.find("above it, not turning: 'body_world' strays 0.00"), std::string::npos) << why;
  ASSERT_EQ(rig.skeleton.translated.size(), 1u);
  EXPECT_EQ(rig.skeleton.names[rig.skeleton.translated[0]], "b_spine0");
  const int spine1 = rig.skeleton.find("b_spine1");
  EXPECT_NEAR(rig.skeleton.offsets[spine1].y(), 0.12, 0.0005);  // its mean, metres
  // Folding drops the jitter, and nothing else: joint positions within the jitter's 0.5 mm.
  Motion folded = fold_motion(m, rig);
  Motion back = unfold_motion(folded, rig);
  EXPECT_LT(test::max_position_error(m, back), 0.0011);
  // A joint translating further than the threshold is refused, naming it.
  Motion moved = m;
  for (int f = 0; f < moved.frames; ++f) moved.translation(f, 2).y() += 0.01 * (f % 2);
  try {
    fold_motion(moved, rig);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'b_spine1' translates"), std::string::npos)
        << e.what();
  }
}

TEST(FeatureRig, NamedRootsAndTheirErrors) {
  Motion m = twh_motion(10);
  RigSurvey survey;
  survey.add(m);
  EXPECT_EQ(make_feature_rig(m.skeleton, survey, "body_world", "k").root, 0);
  try {
    make_feature_rig(m.skeleton, survey, "nope", "c.yaml: data.root_joint");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml: data.root_joint: 'nope' is not a joint"),
              std::string::npos)
        << e.what();
  }
  // A joint whose siblings would be left out of the features.
  EXPECT_THROW(make_feature_rig(m.skeleton, survey, "b_spine1", "k"), InputError);
  // A plain humanoid keeps its root.
  Motion h = test::make_motion("ZXY", 20, 30);
  RigSurvey hs;
  hs.add(h);
  FeatureRig hr = make_feature_rig(h.skeleton, hs, "auto", "k");
  EXPECT_EQ(hr.root, 0);
  EXPECT_FALSE(hr.folds());
  EXPECT_TRUE(hr.skeleton.translated.empty());
}

TEST(FeatureRig, DifferentiableFkReadsTranslationColumns) {
  Motion m = twh_motion(20);
  FeatureRig rig = auto_rig(m);
  Motion folded = fold_motion(m, rig);
  FeatureMatrix f = motion_to_features(folded);
  auto t = torch::from_blob(f.data(), {1, f.rows(), f.cols()}, torch::kFloat32).clone();
  auto p = forward_kinematics(t, rig.skeleton).positions;  // [1, K, J, 3]
  auto ref = world_positions(folded);
  const int J = folded.joints();
  double worst = 0;
  for (int k = 0; k < folded.frames; ++k) {
    for (int j = 0; j < J; ++j) {
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, std::abs(p[0][k][j][a].item<double>() - ref[k * J + j][a]));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

// A TWH-like dataset of four conversations: preprocess with mirroring, train a few steps,
// generate the test session; the BVH written has the source hierarchy and its body moves.
TEST(FeatureRig, TwhLikeDatasetPreprocessesTrainsAndGeneratesTheSourceHierarchy) {
  test::TempDir dir;
  std::string m = "name: twh\nlength_unit: cm\nsessions:\n";
  for (int s = 0; s < 4; ++s) {
    m += fmt::format("  - id: s{:02}\n    people:\n", s);
    for (int p = 0; p < 2; ++p) {
      const std::string base = fmt::format("s{:02}_{}", s, "ab"[p]);
      // Half the captures with a real capture's noise (the GENEA 2023 held-out pair: one noisy,
      // one exact), all of them read alike.
      test::write_text(dir / ("data/" + base + ".bvh"),
                       test::make_twh_like_bvh_text(481, 60, 3.0 * s + 1.5 * p, (s + p) % 2 == 1));
      test::write_tone_wav(dir / ("data/" + base + ".wav"), p ? 330 : 220, 8.0);
      m += fmt::format("      - {{bvh: {}.bvh, audio: {}.wav}}\n", base, base);
    }
  }
  test::write_text(dir / "data/manifest.yaml", m);
  Config c;
  c.data.manifest = dir / "data/manifest.yaml";
  c.data.store = dir / "store.h5";
  c.data.val_fraction = 0, c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.model.hidden = 32, c.model.blocks = 1, c.model.heads = 2, c.model.ff_mult = 2;
  c.train.steps = 4, c.train.batch_size = 4, c.train.checkpoint_every = 4;
  c.infer.ddim.steps = 2, c.infer.video = false;
  c.runtime.threads = 1;
  const std::string cfg = dir / "c.yaml";
  test::write_text(cfg, dump_config(c));
  auto r = test::run_shell(test::cli() + " preprocess --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("features' root b_root: the topmost joint that turns"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("above it, not turning: 'body_world' strays 0.00"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("translations within 2 mm held at their mean: b_spine1"),
            std::string::npos)
      << r.output;
  {
    ClipStore store(c.data.store);
    EXPECT_EQ(store.meta().root_joint, "b_root");
    EXPECT_EQ(store.meta().motion_dim, 3 * 23 + 6 + 3);
    EXPECT_EQ(store.meta().source.size(), 24);
    EXPECT_EQ(store.meta().rotation_order, "ZXY");
  }
  if (test::run_shell(std::string("/usr/bin/python3 -c 'import h5py'")).exit_code == 0) {
    auto h = test::run_shell(
        "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1]); a=f.attrs; "
        "print([x.decode() if isinstance(x, bytes) else x for x in a['translated_joints']], "
        "a['root_joint'], int(f['mirrored'][:].sum()))\" " +
        std::string(c.data.store));
    EXPECT_EQ(h.exit_code, 0) << h.output;
    EXPECT_NE(h.output.find("['b_spine0'] b_root"), std::string::npos) << h.output;
    EXPECT_EQ(h.output.find(" 0\n"), std::string::npos) << "no mirrored clips: " << h.output;
  }
  r = test::run_shell(test::cli() + " train --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --out " + (dir / "gen"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string session;
  for (auto& e : std::filesystem::directory_iterator(dir / "gen"))
    if (e.is_directory()) session = e.path().filename();
  ASSERT_FALSE(session.empty());
  Bvh src = read_bvh(dir / ("data/" + session + "_a.bvh"));
  Bvh gen = read_bvh(dir / ("gen/" + session + "/person_a.bvh"));
  ASSERT_EQ(gen.joints.size(), src.joints.size());
  for (size_t j = 0; j < src.joints.size(); ++j) {
    EXPECT_EQ(gen.joints[j].name, src.joints[j].name);
    EXPECT_EQ(gen.joints[j].parent, src.joints[j].parent);
    EXPECT_EQ(gen.joints[j].channels, src.joints[j].channels) << src.joints[j].name;
  }
  ASSERT_GT(gen.frames, 100);
  // body_world: horizontal travel only; b_root: the height and the turning.
  double travel = 0, y_max = 0, rot_max = 0, height_min = 1e9, turn = 0;
  const double* first = gen.frame(0);
  for (int f = 0; f < gen.frames; ++f) {
    const double* v = gen.frame(f);
    travel = std::max(travel, std::hypot(v[0] - first[0], v[2] - first[2]));
    y_max = std::max(y_max, std::abs(v[1]));
    for (int k = 3; k < 6; ++k) rot_max = std::max(rot_max, std::abs(v[k]));
    height_min = std::min(height_min, v[6 + 1]);
    turn = std::max(turn, std::abs(v[6 + 5] - first[6 + 5]));  // b_root's Yrotation
  }
  EXPECT_GT(travel, 0.01);  // metres: the generated body travels
  EXPECT_LT(y_max, 1e-6);
  EXPECT_LT(rot_max, 1e-6);
  EXPECT_GT(height_min, 0.3);  // the body stands on its legs, not on the floor
  EXPECT_GT(turn, 0.1);        // degrees
}

// The lines that report an error (the run directory's info line may precede them).
int error_lines(const std::string& output) {
  int n = 0;
  for (size_t at = output.find("error:"); at != std::string::npos;
       at = output.find("error:", at + 1))
    ++n;
  return n;
}

TEST(FeatureRig, CliErrorsAreOneLine) {
  test::TempDir dir;
  std::string m = "name: twh\nlength_unit: cm\nsessions:\n";
  for (int s = 0; s < 2; ++s) {
    m += fmt::format("  - id: s{:02}\n    people:\n", s);
    for (int p = 0; p < 2; ++p) {
      const std::string base = fmt::format("s{:02}_{}", s, "ab"[p]);
      // Session 1's second person: a TWH skeleton whose spine has no position channels.
      std::string text = test::make_twh_like_bvh_text(121, 60);
      if (s == 1 && p == 1) {
        Bvh b = parse_bvh(text);
        Motion mo = bvh_to_motion(b);
        mo.skeleton.position_channels[2] = false;
        mo.skeleton.translated = {1};  // b_root only
        std::vector<Eigen::Vector3d> t;
        for (int f = 0; f < mo.frames; ++f) t.push_back(mo.translation(f, 0));
        mo.translations = t;
        text = format_bvh(motion_to_bvh(mo, parse_euler_order("ZXY")));
      }
      test::write_text(dir / ("data/" + base + ".bvh"), text);
      test::write_tone_wav(dir / ("data/" + base + ".wav"), 220, 2.0);
      m += fmt::format("      - {{bvh: {}.bvh, audio: {}.wav}}\n", base, base);
    }
  }
  test::write_text(dir / "data/manifest.yaml", m);
  Config c;
  c.data.manifest = dir / "data/manifest.yaml";
  c.data.store = dir / "store.h5";
  c.run.dir = dir / "run";
  const std::string cfg = dir / "c.yaml";
  test::write_text(cfg, dump_config(c));
  auto r = test::run_shell(test::cli() + " preprocess --config " + cfg);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(error_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("s01_b.bvh: joint 'b_spine0' has no position channels"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("s00_a.bvh"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(c.data.store));
  // A root that names no joint.
  test::write_text(dir / "data/s01_b.bvh", test::make_twh_like_bvh_text(121, 60));
  r = test::run_shell(test::cli() + " preprocess --config " + cfg + " --set data.root_joint=Hips");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(error_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("data.root_joint: 'Hips' is not a joint"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sa
