#include "train/trainer.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/errors.h"
#include "data/dataset/preprocess.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"
#include "train/checkpoint.h"
#include "train/step_draws.h"

namespace sa {
namespace {

// The dropout masks: each stream alone with p, both together with b besides, so both are
// missing with b + (1 - b) p²; b = 0 draws exactly what the draws without it did.
TEST(StepDraws, BothStreamsDroppedTogetherAtTheirRate) {
  const int64_t N = 200000;
  StepDraws plain = draw_step(7, N, 2, 3, 1000, DropoutRates{0.2, 0.2, 0.0});
  StepDraws both = draw_step(7, N, 2, 3, 1000, DropoutRates{0.2, 0.2, 0.1});
  auto share = [&](const at::Tensor& m) { return m.to(at::kDouble).mean().item<double>(); };
  EXPECT_NEAR(share(plain.drop_self & plain.drop_partner), 0.04, 0.002);
  EXPECT_NEAR(share(both.drop_self & both.drop_partner), 0.1 + 0.9 * 0.04, 0.003);
  EXPECT_NEAR(share(both.drop_self), 0.1 + 0.9 * 0.2, 0.003);
  // The same steps, noise and place draws: the extra rate only adds to the masks.
  EXPECT_TRUE(at::equal(plain.t, both.t));
  EXPECT_TRUE(at::equal(plain.noise, both.noise));
  EXPECT_TRUE(at::equal(plain.drop_place, both.drop_place));
  EXPECT_TRUE(at::equal(plain.drop_self & both.drop_self, plain.drop_self));
  // The motion energy's mask: drawn last, at its rate; none at 0, the rest unchanged.
  StepDraws energy = draw_step(7, N, 2, 3, 1000, DropoutRates{0.2, 0.2, 0.1, 0.3});
  EXPECT_NEAR(share(energy.drop_energy), 0.3, 0.003);
  EXPECT_EQ(share(both.drop_energy), 0.0);
  EXPECT_TRUE(at::equal(energy.noise, both.noise));
  EXPECT_TRUE(at::equal(energy.drop_self, both.drop_self));
  EXPECT_TRUE(at::equal(energy.drop_partner, both.drop_partner));
  // Self-conditioning's mask: after the energy's, at its rate; none at 0, the rest unchanged.
  StepDraws self = draw_step(7, N, 2, 3, 1000, DropoutRates{0.2, 0.2, 0.1, 0.3, 0.5});
  EXPECT_NEAR(share(self.self_condition), 0.5, 0.003);
  EXPECT_EQ(share(energy.self_condition), 0.0);
  EXPECT_TRUE(at::equal(self.noise, energy.noise));
  EXPECT_TRUE(at::equal(self.drop_self, energy.drop_self));
  EXPECT_TRUE(at::equal(self.drop_energy, energy.drop_energy));
}

// train.low_t_share: that share of the steps drawn from [0, low_t_max), the rest as before (the
// same draw where not replaced); at 0 every draw is the uniform one's.
TEST(StepDraws, LowStepsDrawnAtTheirShare) {
  const int64_t N = 200000;
  DropoutRates rates{0.2, 0.2, 0.1};
  StepDraws plain = draw_step(7, N, 2, 3, 1000, rates);
  rates.low_t_share = 0.25;
  rates.low_t_max = 100;
  StepDraws low = draw_step(7, N, 2, 3, 1000, rates);
  auto share = [&](const at::Tensor& m) { return m.to(at::kDouble).mean().item<double>(); };
  // Uniform over [0, 1000) gives t < 100 a tenth of the time; a quarter drawn there besides.
  EXPECT_NEAR(share(plain.t < 100), 0.1, 0.003);
  EXPECT_NEAR(share(low.t < 100), 0.25 + 0.75 * 0.1, 0.004);
  EXPECT_EQ(low.t.max().item<int64_t>(), 999);
  EXPECT_GE(low.t.min().item<int64_t>(), 0);
  const at::Tensor changed = low.t != plain.t;
  EXPECT_TRUE(at::all(low.t.masked_select(changed) < 100).item<bool>());
  EXPECT_NEAR(share(changed), 0.25 * 0.999, 0.004);  // equal to the uniform draw 1 in 1000
  EXPECT_TRUE(at::equal(plain.noise, low.noise));
  EXPECT_TRUE(at::equal(plain.drop_self, low.drop_self));
}

// A preprocessed fixture store (4 sessions: 32 train clips with mirroring, 8 val, 8 test)
// and a small-model config writing into `dir`/run.
Config fixture_config(const test::TempDir& dir) {
  Config c;
  c.data.manifest = test::make_generic_dataset(dir / "data", 4);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = c.data.test_fraction = 0.25;
  c.runtime.seed = 11;
  c.run.dir = dir / "run";
  c.model.hidden = 64;
  c.model.blocks = 2;
  c.model.heads = 4;
  c.model.ff_mult = 2;
  c.train.batch_size = 8;
  c.train.lr = 5e-4;
  c.train.log_every = 10;
  c.train.val_every = 0;
  c.train.val_batches = 4;
  preprocess(c);
  return c;
}

std::string write_config(const test::TempDir& dir, const Config& c, const std::string& name) {
  std::string path = dir / name;
  test::write_text(path, dump_config(c));
  return path;
}

std::vector<at::Tensor> checkpoint_weights(const std::string& path) {
  CheckpointMeta meta = read_checkpoint_meta(path);
  ModelConfig m;
  m.hidden = 64, m.blocks = 2, m.heads = 4, m.ff_mult = 2;
  Denoiser model(DenoiserOptions{meta.motion_dim, meta.audio_dim, m});
  load_checkpoint(path, model, nullptr, nullptr);
  std::vector<at::Tensor> out;
  for (auto& p : model->parameters()) out.push_back(p.detach().clone());
  return out;
}

double max_difference(const std::vector<at::Tensor>& a, const std::vector<at::Tensor>& b) {
  double worst = a.size() == b.size() ? 0 : 1e30;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    worst = std::max(worst, (a[i] - b[i]).abs().max().item<double>());
  }
  return worst;
}

TEST(Trainer, StepSeedsAndBatchesAreDeterministic) {
  EXPECT_EQ(step_seed(3, 7), step_seed(3, 7));
  EXPECT_NE(step_seed(3, 7), step_seed(3, 8));
  EXPECT_NE(step_seed(3, 7), step_seed(4, 7));
  std::vector<int64_t> pool{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto b = sample_batch(pool, 6, 42);
  EXPECT_EQ(b, sample_batch(pool, 6, 42));
  std::sort(b.begin(), b.end());
  EXPECT_EQ(std::unique(b.begin(), b.end()), b.end());  // no repeats within a batch
  EXPECT_EQ(sample_batch(pool, 25, 1).size(), 25u);
}

TEST(Trainer, LossFallsAndHeldOutErrorBeatsTheUntrainedModel) {
  test::TempDir dir;
  Config c = fixture_config(dir);
  c.train.steps = 240;
  ClipDataset data(c.data.store, 1000);
  NoiseSchedule schedule(c.diffusion);
  Denoiser untrained(DenoiserOptions{data.meta().motion_dim, data.meta().audio_dim, c.model});
  double before = denoising_loss(untrained, schedule, Prediction::kEps, data, data.indices("test"),
                                 8, 4, 99, at::kCPU);
  Distributed dist;
  TrainResult r = train_model(c, c.run.dir, {}, dist);
  EXPECT_EQ(r.steps, 240);
  // The metrics log: one JSON line per logged step with the documented keys.
  std::ifstream in(c.run.dir + "/metrics.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 24u);
  for (const char* key : {"step", "loss", "lr", "samples_per_s"})
    EXPECT_TRUE(lines[0].contains(key)) << key;
  EXPECT_TRUE(lines.back().contains("val_loss"));
  double first = lines.front()["loss"], last = lines.back()["loss"];
  EXPECT_LT(last, 0.5 * first) << "loss " << first << " -> " << last;
  EXPECT_EQ(test::read_text(c.run.dir + "/training_curve.png").substr(1, 3), "PNG");
  // The trained weights denoise held-out clips better than the untrained ones.
  Denoiser trained(DenoiserOptions{data.meta().motion_dim, data.meta().audio_dim, c.model});
  load_checkpoint(r.last_checkpoint, trained, nullptr, nullptr);
  double after = denoising_loss(trained, schedule, Prediction::kEps, data, data.indices("test"), 8,
                                4, 99, at::kCPU);
  EXPECT_LT(after, 0.7 * before) << "held-out eps MSE " << before << " -> " << after;
  std::printf("train loss %.4f -> %.4f; held-out eps MSE untrained %.4f, trained %.4f\n", first,
              last, before, after);
}

// A quickstart run's tb/ (configs/quickstart.yaml: its model, its six auxiliary losses, its
// logging; on the fixture's small corpus, 40 steps) read back by an independent reader
// (tests/train/read_tensorboard.py): every metrics.jsonl scalar with its step, its value as
// float32 and its time, nothing else, and the resolved config as text; a resumed run leaves one
// log holding each step once.
TEST(Trainer, TensorBoardHoldsEveryMetricsScalar) {
  if (test::run_shell("protoc --version && /usr/bin/python3 -c 'import google.protobuf'")
          .exit_code != 0)
    SA_SKIP_WITHOUT_SETUP("no protoc or python3-protobuf (scripts/setup.sh installs them)");
  test::TempDir dir;
  Config c = load_config(std::string(SA_SOURCE_DIR) + "/configs/quickstart.yaml");
  c.data.manifest = test::make_generic_dataset(dir / "data", 4);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.train.steps = 40;
  c.train.val_every = 20;
  c.train.checkpoint_every = 20;
  c.runtime.threads = 1;
  preprocess(c);
  auto read = [&] {
    auto r = test::run_shell("/usr/bin/python3 " + std::string(SA_SOURCE_DIR) +
                             "/tests/train/read_tensorboard.py " + c.run.dir + "/tb " +
                             std::string(SA_SOURCE_DIR) + "/train/tensorboard/event.proto");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output.substr(r.output.find('{')));
  };
  auto check = [&](const nlohmann::json& tb) {
    std::ifstream in(c.run.dir + "/metrics.jsonl");
    std::map<std::string, nlohmann::json> want;
    int lines = 0;
    for (std::string l; std::getline(in, l); ++lines) {
      const auto j = nlohmann::json::parse(l);
      for (const auto& [k, v] : j.items()) {
        if (k == "step" || k == "wall_time") continue;
        want[k].push_back({j["step"], static_cast<double>(v.get<float>()), j["wall_time"]});
      }
    }
    EXPECT_EQ(tb["files"], 1);
    for (const char* k :
         {"loss", "loss_diffusion", "loss_velocity", "loss_fk", "loss_fk_velocity", "loss_foot",
          "loss_floor", "loss_root_consistency", "lr", "samples_per_s", "val_loss"})
      EXPECT_TRUE(want.count(k)) << k;
    EXPECT_EQ(tb["scalars"].size(), want.size());
    for (const auto& [k, rows] : want) EXPECT_EQ(tb["scalars"][k], rows) << k;
    EXPECT_EQ(tb["plugins"]["config"], "text");
    EXPECT_NE(tb["texts"]["config"].get<std::string>().find("    tensorboard: true"),
              std::string::npos);
    return lines;
  };
  const std::string cfg = write_config(dir, c, "tb.yaml");
  auto r = test::run_shell(test::cli() + " train --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("TensorBoard events: " + c.run.dir + "/tb/events.out.tfevents."),
            std::string::npos)
      << r.output;
  EXPECT_EQ(check(read()), 4);
  // Resumed to 60 steps: the log written again, once.
  r = test::run_shell(test::cli() + " train --config " + cfg + " --set train.steps=60 --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("replacing 1 earlier file(s)"), std::string::npos) << r.output;
  const nlohmann::json tb = read();
  EXPECT_EQ(check(tb), 6);
  EXPECT_EQ(tb["scalars"]["loss"].size(), 6u);
  // train.tensorboard: false writes none.
  std::filesystem::remove_all(c.run.dir);
  r = test::run_shell(test::cli() + " train --config " + cfg +
                      " --set train.tensorboard=false --set train.steps=10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(c.run.dir + "/tb"));
}

TEST(Trainer, RefusesAStoreWithOtherAudioFeatures) {
  test::TempDir dir;
  Config c = fixture_config(dir);
  c.audio.features = "wavlm";
  c.audio.wavlm_dir = dir / "wavlm";
  Distributed dist;
  try {
    train_model(c, c.run.dir, {}, dist);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds audio features 'mel'"), std::string::npos)
        << e.what();
  }
}

// Kills a training process with SIGKILL after its first checkpoint, resumes it, and compares
// the final weights with an uninterrupted run.
TEST(Trainer, ResumeAfterSigkillMatchesAnUninterruptedRun) {
  test::TempDir dir;
  Config c = fixture_config(dir);
  c.train.steps = 60;
  c.train.checkpoint_every = 20;
  c.runtime.threads = 1;
  Config straight = c;
  straight.run.dir = dir / "straight";
  std::string killed_cfg = write_config(dir, c, "killed.yaml");
  std::string straight_cfg = write_config(dir, straight, "straight.yaml");
  auto r = test::run_shell(test::cli() + " train --config " + straight_cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  std::string pid_file = dir / "pid";
  test::run_shell("(" + test::cli() + " train --config " + killed_cfg + " > " +
                  (dir / "killed.log") + " 2>&1 & echo $! > " + pid_file + ")");
  std::string pid = test::read_text(pid_file);
  pid.erase(pid.find_last_not_of(" \n") + 1);
  const std::string first = c.run.dir + "/checkpoints/step_000020.pt";
  for (int i = 0; i < 600 && !std::filesystem::exists(first); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(std::filesystem::exists(first)) << test::read_text(dir / "killed.log");
  test::run_shell("kill -9 " + pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_FALSE(std::filesystem::exists(c.run.dir + "/checkpoints/step_000060.pt"))
      << "the run finished before it was killed";
  // Whatever the kill interrupted, last.pt is a whole checkpoint.
  EXPECT_GE(read_checkpoint_meta(c.run.dir + "/checkpoints/last.pt").step, 20);
  r = test::run_shell(test::cli() + " train --config " + killed_cfg + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  double diff = max_difference(checkpoint_weights(c.run.dir + "/checkpoints/last.pt"),
                               checkpoint_weights(straight.run.dir + "/checkpoints/last.pt"));
  EXPECT_LT(diff, 1e-5);
  std::printf("resumed vs uninterrupted: max weight difference %.3g\n", diff);
  // The metrics of the resumed run hold each step once.
  std::ifstream in(c.run.dir + "/metrics.jsonl");
  std::vector<int64_t> steps;
  for (std::string l; std::getline(in, l);) steps.push_back(nlohmann::json::parse(l)["step"]);
  EXPECT_EQ(steps.size(), 6u);
  EXPECT_TRUE(std::is_sorted(steps.begin(), steps.end()));
}

// Two ranks on 127.0.0.1 with batch B each end where one process with batch 2B does.
TEST(Trainer, TwoGlooRanksMatchOneProcessWithTheDoubleBatch) {
  if (!distributed_available()) GTEST_SKIP() << "this build has no c10d Gloo backend";
  test::TempDir dir;
  Config c = fixture_config(dir);
  c.train.steps = 3;
  c.train.checkpoint_every = 3;
  c.runtime.threads = 1;
  Config single = c;
  single.train.batch_size = 8;
  single.run.dir = dir / "single";
  Config ranks = c;
  ranks.train.batch_size = 4;
  ranks.run.dir = dir / "ranks";
  std::string single_cfg = write_config(dir, single, "single.yaml");
  std::string ranks_cfg = write_config(dir, ranks, "ranks.yaml");
  auto r = test::run_shell(test::cli() + " train --config " + single_cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int port = 29000 + static_cast<int>(getpid() % 2000);
  std::string env = "MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port) + " WORLD_SIZE=2 ";
  r = test::run_shell("(RANK=1 " + env + test::cli() + " train --config " + ranks_cfg + " > " +
                      (dir / "rank1.log") + " 2>&1 &); RANK=0 " + env + "timeout 300 " +
                      test::cli() + " train --config " + ranks_cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output << test::read_text(dir / "rank1.log");
  double diff = max_difference(checkpoint_weights(ranks.run.dir + "/checkpoints/last.pt"),
                               checkpoint_weights(single.run.dir + "/checkpoints/last.pt"));
  EXPECT_LT(diff, 1e-5);
  std::printf("2 ranks x batch 4 vs 1 process x batch 8: max weight difference %.3g\n", diff);
}

}  // namespace
}  // namespace sa
