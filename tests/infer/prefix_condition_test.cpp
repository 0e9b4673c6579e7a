// model.prefix_condition end to end: the known frames' flag in the denoiser, the training draws
// of a known prefix, the sampler handing the network the known frames clean, and a
// prefix-conditioned model that trains, saves and generates.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "infer/sampler.h"
#include "model/noise_schedule.h"
#include "model/prediction.h"
#include "tests/infer/tiny_training.h"
#include "tests/test_utils.h"
#include "train/step_draws.h"

namespace sa {
namespace {

ModelConfig prefix_model() {
  ModelConfig m = test::tiny_model_config();
  m.prefix_condition = true;
  return m;
}

TEST(PrefixCondition, KnownMaskFlagsEachRowsFirstFrames) {
  const at::Tensor mask = known_mask(torch::tensor({0, 2, 4}, torch::kLong), 4);
  ASSERT_EQ(mask.sizes(), (std::vector<int64_t>{3, 4, 1}));
  const at::Tensor want = torch::tensor({0, 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1}, torch::kFloat32);
  EXPECT_TRUE(torch::equal(mask.flatten(), want));
}

// The flag is one more column per frame of the front end; none given is no frame known; the
// flag moves the prediction; a model without the option ignores it.
TEST(PrefixCondition, TheDenoiserReadsTheFlagOnlyWhenAsked) {
  torch::manual_seed(3);
  Denoiser d(DenoiserOptions{12, 6, prefix_model()});
  test::make_live(d);
  torch::NoGradGuard g;
  ASSERT_TRUE(d->prefix_conditioned());
  EXPECT_EQ(test::front_end_columns(d), (12 + 1) * prefix_model().cnn_kernel);
  const test::TinyWindow w;
  const at::Tensor none;
  auto call = [&](Denoiser& m, const at::Tensor& known) {
    return m(w.x, w.t, w.a, w.b, w.s, none, none, none, none, none, known);
  };
  const at::Tensor known = torch::tensor({5, 9}, torch::kLong);
  EXPECT_TRUE(torch::equal(call(d, none), call(d, torch::zeros({2}, torch::kLong))));
  EXPECT_GT((call(d, known) - call(d, none)).abs().max().item<float>(), 1e-4);
  EXPECT_THROW(call(d, torch::tensor({5}, torch::kLong)), c10::Error);
  ModelConfig plain_config = prefix_model();
  plain_config.prefix_condition = false;
  Denoiser plain(DenoiserOptions{12, 6, plain_config});
  test::make_live(plain);
  EXPECT_FALSE(plain->prefix_conditioned());
  EXPECT_TRUE(torch::equal(call(plain, known), call(plain, none)));
}

// train.prefix_rate: a share of the clips gets a known prefix of 1 to K - 1 frames, drawn after
// every other draw, so a rate of 0 draws exactly what the draws without it did.
TEST(PrefixCondition, TrainingDrawsAKnownPrefixAtItsRate) {
  const int64_t N = 100000, K = 10;
  StepDraws plain = draw_step(7, N, K, 3, 1000, DropoutRates{0.2, 0.2, 0.1, 0.3, 0.5});
  StepDraws prefix = draw_step(7, N, K, 3, 1000, DropoutRates{0.2, 0.2, 0.1, 0.3, 0.5, 0.4});
  EXPECT_EQ(plain.known.count_nonzero().item<int64_t>(), 0);
  const at::Tensor given = prefix.known > 0;
  EXPECT_NEAR(given.to(at::kDouble).mean().item<double>(), 0.4, 0.005);
  EXPECT_EQ(prefix.known.min().item<int64_t>(), 0);
  EXPECT_EQ(prefix.known.max().item<int64_t>(), K - 1);
  EXPECT_EQ(prefix.known.masked_select(given).min().item<int64_t>(), 1);
  // Uniform over 1..K-1: each length about 1/9 of the given clips.
  const double ones = (prefix.known == 1).to(at::kDouble).sum().item<double>();
  EXPECT_NEAR(ones / given.sum().item<double>(), 1.0 / (K - 1), 0.01);
  EXPECT_TRUE(at::equal(plain.t, prefix.t));
  EXPECT_TRUE(at::equal(plain.noise, prefix.noise));
  EXPECT_TRUE(at::equal(plain.self_condition, prefix.self_condition));
  EXPECT_TRUE(at::equal(plain.drop_energy, prefix.drop_energy));
}

// Three deterministic DDIM steps with three known frames, written out: a prefix-conditioned
// model reads them clean (clamped) with the flag at every step, where inpainting by replacement
// noises them to the step's level; the output's known frames are the prefix itself.
TEST(PrefixCondition, TheSamplerGivesTheKnownFramesClean) {
  torch::manual_seed(4);
  Denoiser model(DenoiserOptions{12, 6, prefix_model()});
  test::make_live(model);
  model->eval();
  const NoiseSchedule schedule{DiffusionConfig{}};
  DdimOptions ddim;
  ddim.steps = 3, ddim.cfg_scale = 1.5, ddim.eta = 0, ddim.clamp_x0 = 2.0;
  RoundInput in = test::tiny_round_input(16);
  in.prefix = torch::randn({2, 3, 12}) * 3;
  at::Generator gen = at::detail::createCPUGenerator(9);
  const at::Tensor sampled = sample_round(model, schedule, Prediction::kX0, nullptr, ddim, in, gen);

  auto by_hand = [&](bool clean) {
    torch::NoGradGuard g;
    at::Generator hand = at::detail::createCPUGenerator(9);
    at::Tensor x = torch::randn({2, 16, 12}, hand, torch::kFloat32), x0;
    const auto ts = ddim_timesteps(schedule.steps(), ddim.steps);
    const at::Tensor prefix_in = in.prefix.clamp(-ddim.clamp_x0, ddim.clamp_x0);
    const at::Tensor known = torch::full({2}, 3, torch::kLong), none;
    const at::Tensor drop =
        torch::cat({torch::zeros({2}, torch::kBool), torch::ones({2}, torch::kBool)});
    auto two = [](const at::Tensor& v) { return torch::cat({v, v}); };
    for (size_t i = 0; i < ts.size(); ++i) {
      const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
      const auto tv = torch::full({2}, t, torch::kLong);
      x.narrow(1, 0, 3).copy_(
          clean
              ? prefix_in
              : schedule.q_sample(prefix_in, tv, torch::randn({2, 3, 12}, hand, torch::kFloat32)));
      auto both = model(two(x), two(tv), two(in.audio_self), two(in.audio_partner), two(in.state),
                        drop, drop, none, none, none, two(known));
      auto out = 1.5 * both.narrow(0, 0, 2) - 0.5 * both.narrow(0, 2, 2);
      Denoised den = from_prediction(schedule, Prediction::kX0, x, tv, out);
      x0 = den.x0.clamp(-ddim.clamp_x0, ddim.clamp_x0);
      x0.narrow(1, 0, 3).copy_(in.prefix);
      x = schedule.ddim_step(x0, den.eps, t, t_prev, 0.0);
    }
    return x0;
  };
  EXPECT_TRUE(torch::allclose(sampled, by_hand(true), 1e-5, 1e-6));
  EXPECT_TRUE(torch::equal(sampled.narrow(1, 0, 3), in.prefix));
  EXPECT_GT((sampled - by_hand(false)).abs().max().item<float>(), 1e-3);
}

// A prefix-conditioned (and self-conditioned) model trains, loads from its checkpoint with the
// front end's extra column, and generates finite motion over several rounds.
TEST(PrefixCondition, APrefixConditionedModelTrainsAndGenerates) {
  at::set_num_threads(1);
  test::TempDir dir;
  Config c = test::tiny_training_config(dir, 3, 0.34);
  c.model.prefix_condition = true;
  c.model.self_condition = true;
  test::preprocess_and_train(c);
  test::expect_generates_finite_motion(c, dir);
}

}  // namespace
}  // namespace sa
