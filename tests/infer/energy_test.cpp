// model.energy_condition end to end: training sets the clip energy's channels and the training
// clips' distribution in the checkpoint, and generation gives each person and round an energy
// from it as infer.energy says, recorded per round.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "data/audio/audio_features.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/preprocess.h"
#include "data/dataset/synthetic.h"
#include "data/motion/joint_sets.h"
#include "infer/dyad_generator.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/infer/tiny_training.h"
#include "tests/test_utils.h"
#include "train/clip_dataset.h"
#include "train/clip_energy.h"
#include "train/trainer.h"

namespace sa {
namespace {

double normal_cdf(double g) { return 0.5 * std::erfc(-g / std::sqrt(2.0)); }

// The normal value of quantile q, by bisection.
double normal_value(double q) {
  double lo = -10, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<std::string> joint_names(const Skeleton& s, const std::vector<int>& joints) {
  std::vector<std::string> out;
  for (int j : joints) out.push_back(s.names[j]);
  return out;
}

// The arms the energy reads: each hand and its parents up to the chest.
TEST(EnergyCondition, ReadsTheArmsFromTheShoulderToTheHand) {
  const Skeleton s = synthetic_skeleton();
  EXPECT_EQ(joint_names(s, arm_joints(s)),
            (std::vector<std::string>{"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                                      "RightShoulder", "RightArm", "RightForeArm", "RightHand"}));
  // A hand with fingers is still read: the fingers are its children, not its parents.
  Skeleton f = s;
  const int hand = f.find("LeftHand");
  for (const char* n : {"LeftThumb", "LeftIndex"}) {
    f.names.push_back(n);
    f.parents.push_back(hand);
    f.offsets.emplace_back(0.05, 0, 0);
    f.end_sites.emplace_back(std::nullopt);
  }
  EXPECT_EQ(joint_names(f, arm_joints(f)), joint_names(s, arm_joints(s)));
}

TEST(EnergyCondition, TrainingKeepsTheClipsEnergiesAndGenerationDrawsFromThem) {
  at::set_num_threads(1);
  test::TempDir dir;
  Config c = test::tiny_training_config(dir, 2, 0);
  c.model.energy_condition = true;
  preprocess(c);
  Distributed dist;
  train_model(c, c.run.dir, {}, dist);

  // The checkpoint's energies are the training clips' own, read over the arms' rotations (the
  // fixture's arm and hand on each side).
  ClipDataset data(c.data.store, 1000, c.train.normalisation, c.train.std_floor);
  const Skeleton skeleton = store_skeleton(data.meta());
  const at::Tensor w = energy_channel_weights(skeleton, data.std());
  EXPECT_EQ(joint_names(skeleton, arm_joints(skeleton)),
            (std::vector<std::string>{"LeftArm", "LeftHand", "RightArm", "RightHand"}));
  const std::vector<int> arms = arm_joints(skeleton);
  EXPECT_EQ((w != 0).sum().item<int64_t>(), 3 * static_cast<int64_t>(arms.size()));
  for (int j : arms)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(w[3 * j + k].item<float>(), data.std()[3 * j + k].item<float>());
  EXPECT_EQ(w[0].item<float>(), 0.0f);  // the root's rotation
  const at::Tensor e = clip_energies(data, data.indices("train"), w);
  ASSERT_EQ(e.numel(), static_cast<int64_t>(data.indices("train").size()));
  DyadGenerator g = load_generator(c.run.dir + "/checkpoints/last.pt", c);
  auto at_q = [&](double q) {
    return torch::quantile(e.to(torch::kFloat64), torch::tensor(q, torch::kFloat64)).item<double>();
  };

  AudioFeatureOptions o;
  const std::string data_dir = dir / "data";
  FeatureMatrix a = audio_features(data_dir + "/s00_a.wav", -1, o),
                b = audio_features(data_dir + "/s00_b.wav", -1, o);
  auto energies = [](const GeneratedDyad& out, const char* key) {
    std::vector<std::array<double, 2>> r;
    for (const auto& round : out.rounds)
      r.push_back({round["energy"][key][0].get<double>(), round["energy"][key][1].get<double>()});
    return r;
  };

  // fixed: every round at the quantile's energy.
  Config fixed = c;
  fixed.infer.energy.mode = EnergyMode::kFixed;
  fixed.infer.energy.quantile = 0.9;
  GeneratedDyad f = load_generator(c.run.dir + "/checkpoints/last.pt", fixed).generate(a, b, {}, 3);
  ASSERT_GE(f.rounds.size(), 2u);
  for (const auto& v : energies(f, "energy")) {
    EXPECT_NEAR(v[0], at_q(0.9), 1e-4);
    EXPECT_NEAR(v[1], at_q(0.9), 1e-4);
  }
  EXPECT_EQ(f.rounds[0]["energy"]["mode"], "fixed");

  // draw: a quantile per person and round, its energy read from the distribution; independent
  // rounds at hold 0.
  GeneratedDyad d = g.generate(a, b, {}, 3);
  const auto q0 = energies(d, "quantile"), e0 = energies(d, "energy");
  ASSERT_EQ(q0.size(), f.rounds.size());
  for (size_t r = 0; r < q0.size(); ++r)
    for (int p = 0; p < 2; ++p) {
      EXPECT_GT(q0[r][p], 0.0);
      EXPECT_LT(q0[r][p], 1.0);
      EXPECT_NEAR(e0[r][p], at_q(q0[r][p]), 1e-4) << "round " << r << " person " << p;
    }
  EXPECT_NE(q0[0][0], q0[1][0]);
  EXPECT_NE(q0[0][0], q0[0][1]);
  // The same seed draws the same; the energies move the motion.
  EXPECT_EQ(energies(g.generate(a, b, {}, 3), "quantile"), q0);
  EXPECT_FALSE(f.motion[0].rotations == d.motion[0].rotations);

  // hold: the next round's draw carries `hold` of the last on the normal scale, with the same
  // fresh draws: g_r = hold g_{r-1} + sqrt(1 - hold^2) n_r.
  Config held = c;
  held.infer.energy.hold = 0.8;
  GeneratedDyad h = load_generator(c.run.dir + "/checkpoints/last.pt", held).generate(a, b, {}, 3);
  const auto qh = energies(h, "quantile");
  for (int p = 0; p < 2; ++p) {
    EXPECT_NEAR(qh[0][p], q0[0][p], 1e-12);
    double gprev = normal_value(q0[0][p]);
    for (size_t r = 1; r < qh.size(); ++r) {
      const double expect = normal_cdf(0.8 * gprev + 0.6 * normal_value(q0[r][p]));
      EXPECT_NEAR(qh[r][p], expect, 1e-6) << "round " << r << " person " << p;
      gprev = normal_value(expect);
    }
  }

  // data: each person's own motion's energy over the round's window. Person a's first arm
  // channel turns 0.01 rad a frame, person b stands still.
  Config own = c;
  own.infer.energy.mode = EnergyMode::kData;
  DyadGenerator og = load_generator(c.run.dir + "/checkpoints/last.pt", own);
  EXPECT_THROW(og.generate(a, b, {}, 3), InputError);  // no motion of theirs to read
  StateTracks tracks;
  const int frames = static_cast<int>(a.rows()), D = data.meta().motion_dim;
  for (int p = 0; p < 2; ++p) tracks.motion[p] = FeatureMatrix::Zero(frames, D);
  for (int f = 0; f < frames; ++f) tracks.motion[0](f, 3 * arms[0]) = 0.01f * f;
  GeneratedDyad given = og.generate(a, b, {}, 3, {}, tracks);
  const double moving = std::log(0.01 / (3.0 * arms.size()) + 1e-4), still = std::log(1e-4);
  for (const auto& v : energies(given, "energy")) {
    EXPECT_NEAR(v[0], moving, 1e-4);
    EXPECT_NEAR(v[1], still, 1e-4);
  }
  EXPECT_EQ(given.rounds[0]["energy"]["mode"], "data");

  // off: not given, as the model was trained to move without it (train.energy_dropout).
  Config off = c;
  off.infer.energy.mode = EnergyMode::kOff;
  GeneratedDyad n = load_generator(c.run.dir + "/checkpoints/last.pt", off).generate(a, b, {}, 3);
  EXPECT_EQ(n.rounds[0]["energy"]["mode"], "off");
  EXPECT_FALSE(n.rounds[0]["energy"].contains("energy"));
  EXPECT_FALSE(n.motion[0].rotations == d.motion[0].rotations);
}

}  // namespace
}  // namespace sa
