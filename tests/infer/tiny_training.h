// A tiny model trained for a few steps on the generic fixture dataset, and generation from it:
// the end-to-end tests of a model option (self-conditioning, the prefix condition, the energy).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/config.h"
#include "data/audio/audio_features.h"
#include "data/dataset/preprocess.h"
#include "infer/dyad_generator.h"
#include "infer/sampler.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"
#include "train/trainer.h"

namespace sa::test {

// `sessions` fixture sessions (8 s each) under dir/data, the store and the run in `dir`; a
// 32-wide one-block x0 model, 20 steps of batch 8, 4 DDIM steps, walking when not directed.
inline Config tiny_training_config(const TempDir& dir, int sessions, double val_fraction) {
  Config c;
  c.data.manifest = make_generic_dataset(dir / "data", sessions);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = val_fraction, c.data.test_fraction = 0;
  c.run.dir = dir / "run";
  c.model.hidden = 32, c.model.blocks = 1, c.model.heads = 4, c.model.ff_mult = 2;
  c.diffusion.prediction = "x0";
  c.train.batch_size = 8, c.train.steps = 20, c.train.lr = 5e-4;
  c.train.val_every = val_fraction > 0 ? 10 : 0;
  c.infer.ddim.steps = 4;
  c.infer.placement.state = "walk";
  return c;
}

// c's store made and its model trained; the validation loss finite and above 0.
inline void preprocess_and_train(const Config& c) {
  preprocess(c);
  Distributed dist;
  TrainResult r = train_model(c, c.run.dir, {}, dist);
  EXPECT_TRUE(std::isfinite(r.val_loss)) << r.val_loss;
  EXPECT_GT(r.val_loss, 0);
}

// The trained model loaded from its checkpoint generates the first session's 8 s (three rounds,
// two of them continuing known frames) as finite motion.
inline void expect_generates_finite_motion(const Config& c, const TempDir& dir) {
  DyadGenerator g = load_generator(c.run.dir + "/checkpoints/last.pt", c);
  AudioFeatureOptions o;
  const std::string data_dir = dir / "data";
  FeatureMatrix a = audio_features(data_dir + "/s00_a.wav", -1, o),
                b = audio_features(data_dir + "/s00_b.wav", -1, o);
  GeneratedDyad out = g.generate(a, b, {}, 3);
  ASSERT_GT(out.motion[0].frames, 0);
  EXPECT_EQ(out.rounds.size(), 3u);
  for (int p = 0; p < 2; ++p)
    for (const auto& q : out.motion[p].rotations)
      ASSERT_TRUE(std::isfinite(q.w()) && std::isfinite(q.x()));
}

// The 32-wide one-block model the option tests build by hand (no training), its options set by
// the caller.
inline ModelConfig tiny_model_config() {
  ModelConfig m;
  m.hidden = 32, m.blocks = 1, m.heads = 4, m.ff_mult = 2;
  return m;
}

// Zero-initialised layers made live, so that every input reaches the prediction.
inline void make_live(Denoiser& d) {
  torch::NoGradGuard g;
  for (auto& p : d->named_parameters())
    if (p.key().find("final_out") != std::string::npos ||
        p.key().find("modulation") != std::string::npos)
      p.value().normal_(0, 0.3);
}

// One window of a 12-channel motion and 6 audio columns for two people of 16 frames, at steps 100
// and 700, drawn from the global generator.
struct TinyWindow {
  at::Tensor x = torch::randn({2, 16, 12}), a = torch::randn({2, 16, 6}),
             b = torch::randn({2, 16, 6});
  at::Tensor t = torch::tensor({100, 700}, torch::kLong), s = torch::zeros({2, 16}, torch::kLong);
};

// The columns of the front end's first layer (cnn_kernel frames of its input channels).
inline int64_t front_end_columns(Denoiser& d) {
  for (auto& p : d->named_parameters())
    if (p.key() == "cnn1.weight") return p.value().size(1);
  return -1;
}

// A round's audio and states for two people of `frames` frames and 6 audio columns, drawn from
// the global generator.
inline RoundInput tiny_round_input(int64_t frames) {
  RoundInput in;
  in.audio_self = torch::randn({2, frames, 6});
  in.audio_partner = torch::randn({2, frames, 6});
  in.state = torch::zeros({2, frames}, torch::kLong);
  return in;
}

}  // namespace sa::test
