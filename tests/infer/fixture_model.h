// The generation suite's trained model: a small denoiser on a two-session fixture dataset.
// CTest trains it once per run (the `fixture.generation_model` test, FIXTURES_SETUP) into
// SA_FIXTURE_MODEL_DIR; a test binary run by hand trains its own when that is missing.
#pragma once

#include <filesystem>
#include <string>

#include "core/config.h"
#include "core/fs_util.h"
#include "data/dataset/preprocess.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "train/trainer.h"

namespace sa::test {

// The fixture's config with everything under `dir`.
inline Config fixture_model_config(const std::string& dir) {
  Config c;
  c.data.manifest = dir + "/data/manifest.yaml";
  c.data.store = dir + "/store.h5";
  c.data.val_fraction = c.data.test_fraction = 0;
  c.run.dir = dir + "/run";
  c.model.hidden = 64, c.model.blocks = 2, c.model.heads = 4, c.model.ff_mult = 2;
  c.train.batch_size = 8, c.train.steps = 600, c.train.lr = 5e-4, c.train.val_every = 0;
  // The objective configs/small.yaml uses (the x0 model), its root decoding and CFG interval.
  c.diffusion.prediction = "x0";
  c.train.ema = 0.99;
  c.infer.root.mode = RootDecode::kDrift;
  c.infer.ddim.cfg_min_t = 300;
  return c;
}

// Writes the dataset, preprocesses and trains into `dir`; `dir`/ready marks it complete.
inline Config train_fixture_model(const std::string& dir) {
  std::filesystem::remove_all(dir);
  Config c = fixture_model_config(dir);
  make_generic_dataset(dir + "/data", 2);
  preprocess(c);
  Distributed dist;
  train_model(c, c.run.dir, {}, dist);
  write_file_atomic(dir + "/ready", "trained\n");
  return c;
}

// The model CTest trained, or one trained now into `scratch` when there is none.
inline Config fixture_model(const std::string& scratch) {
#ifdef SA_FIXTURE_MODEL_DIR
  if (std::filesystem::is_regular_file(std::string(SA_FIXTURE_MODEL_DIR) + "/ready"))
    return fixture_model_config(SA_FIXTURE_MODEL_DIR);
#endif
  return train_fixture_model(scratch);
}

}  // namespace sa::test
