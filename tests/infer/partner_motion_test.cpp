// model.partner_motion end to end: the partner's clip found in the store, the denoiser reading
// the partner's noisy motion and its flag, the training draws, the sampler handing each person
// the other's x_t at every step, and a model that trains, saves and generates.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "data/dataset/clip_store.h"
#include "data/dataset/hdf5_file.h"
#include "infer/sampler.h"
#include "model/noise_schedule.h"
#include "model/prediction.h"
#include "tests/infer/tiny_training.h"
#include "tests/test_utils.h"
#include "train/clip_dataset.h"
#include "train/step_draws.h"

namespace sa {
namespace {

ModelConfig partner_model() {
  ModelConfig m = test::tiny_model_config();
  m.partner_motion = true;
  return m;
}

// D + 1 more front-end columns; none given, a NaN row and zeros flagged off are the same; the
// partner moves the prediction, the flag alone too; a model without the option ignores it.
TEST(PartnerMotion, TheDenoiserReadsThePartnerOnlyWhenAsked) {
  torch::manual_seed(5);
  Denoiser d(DenoiserOptions{12, 6, partner_model()});
  test::make_live(d);
  torch::NoGradGuard g;
  ASSERT_TRUE(d->partner_motion_conditioned());
  EXPECT_EQ(test::front_end_columns(d), (12 + 12 + 1) * partner_model().cnn_kernel);
  const test::TinyWindow w;
  const at::Tensor none;
  auto call = [&](Denoiser& m, const at::Tensor& px) {
    return m(w.x, w.t, w.a, w.b, w.s, none, none, none, none, none, none, px);
  };
  const at::Tensor partner = torch::randn({2, 16, 12});
  const at::Tensor nan = torch::full({2, 16, 12}, NAN);
  EXPECT_TRUE(torch::equal(call(d, none), call(d, nan)));
  // A NaN row is that row not given; the other row reads its partner.
  at::Tensor half = partner.clone();
  half[1].fill_(NAN);
  const at::Tensor mixed = call(d, half), given = call(d, partner), alone = call(d, none);
  EXPECT_TRUE(torch::allclose(mixed[0], given[0]));
  EXPECT_TRUE(torch::allclose(mixed[1], alone[1]));
  EXPECT_GT((given - alone).abs().max().item<float>(), 1e-4);
  // Zeros given differ from not given: the flag is read.
  EXPECT_GT((call(d, torch::zeros_like(w.x)) - alone).abs().max().item<float>(), 1e-5);
  EXPECT_THROW(call(d, torch::randn({2, 15, 12})), c10::Error);
  ModelConfig plain_config = partner_model();
  plain_config.partner_motion = false;
  Denoiser plain(DenoiserOptions{12, 6, plain_config});
  test::make_live(plain);
  EXPECT_FALSE(plain->partner_motion_conditioned());
  EXPECT_TRUE(torch::equal(call(plain, partner), call(plain, none)));
  EXPECT_EQ(front_end_channels(DenoiserOptions{12, 6, plain_config}), 12);
  EXPECT_EQ(front_end_channels(DenoiserOptions{12, 6, partner_model()}), 25);
}

// Asked for, the partner's noise and its dropout are drawn after everything else: the other
// draws are the same, the partner's noise is not the person's, and the dropout keeps its rate.
TEST(PartnerMotion, TrainingDrawsThePartnersNoiseLast) {
  const int64_t N = 100000;
  const DropoutRates base{0.2, 0.2, 0.1, 0.3, 0.5, 0.4};
  DropoutRates with = base;
  with.partner_motion = true, with.partner_motion_drop = 0.1;
  StepDraws plain = draw_step(7, N, 4, 3, 1000, base), partner = draw_step(7, N, 4, 3, 1000, with);
  EXPECT_FALSE(plain.partner_noise.defined());
  ASSERT_TRUE(partner.partner_noise.defined());
  EXPECT_EQ(partner.partner_noise.sizes(), partner.noise.sizes());
  EXPECT_TRUE(at::equal(plain.t, partner.t));
  EXPECT_TRUE(at::equal(plain.noise, partner.noise));
  EXPECT_TRUE(at::equal(plain.known, partner.known));
  EXPECT_TRUE(at::equal(plain.self_condition, partner.self_condition));
  EXPECT_FALSE(at::equal(partner.noise, partner.partner_noise));
  EXPECT_NEAR(partner.partner_noise.std().item<double>(), 1.0, 0.01);
  EXPECT_NEAR(partner.drop_partner_motion.to(at::kDouble).mean().item<double>(), 0.1, 0.005);
}

// Each clip's partner is the other person's clip of the same session, frames and mirroring, and
// the batch carries that clip's motion as it carries the clip's own.
TEST(PartnerMotion, EachClipsPartnerIsTheOtherPersonsClipOfTheSameFrames) {
  at::set_num_threads(1);
  test::TempDir dir;
  Config c = test::tiny_training_config(dir, 2, 0.5);
  preprocess(c);
  ClipStore store(c.data.store);
  const std::vector<int64_t> partner = store.partner_clips();
  ASSERT_EQ(static_cast<int64_t>(partner.size()), store.size());
  h5::File file(c.data.store, 'r');
  const auto person = file.read_ints("person"), start = file.read_ints("start_frame");
  const auto mirrored = file.read_bytes("mirrored");
  for (size_t i = 0; i < partner.size(); ++i) {
    const int64_t j = partner[i];
    ASSERT_GE(j, 0) << "clip " << i;
    EXPECT_EQ(partner[static_cast<size_t>(j)], static_cast<int64_t>(i));
    EXPECT_EQ(store.sessions()[j], store.sessions()[i]);
    EXPECT_NE(person[j], person[i]);
    EXPECT_EQ(start[j], start[i]);
    EXPECT_EQ(mirrored[j], mirrored[i]);
  }
  ClipDataset data(c.data.store, 64, "floor", 0.1);
  const TrainBatch b = data.batch({0, 3}, true);
  ASSERT_TRUE(b.has_partner_motion.all().item<bool>());
  EXPECT_TRUE(torch::equal(b.partner_motion, data.batch({partner[0], partner[3]}).motion));
  EXPECT_FALSE(data.batch({0}).partner_motion.defined());
}

// Two deterministic DDIM steps, written out: each person reads the other's x_t (its known frames
// included) in both CFG passes; -1 reads none.
TEST(PartnerMotion, TheSamplerGivesEachPersonThePartnersXt) {
  torch::manual_seed(6);
  Denoiser model(DenoiserOptions{12, 6, partner_model()});
  test::make_live(model);
  model->eval();
  const NoiseSchedule schedule{DiffusionConfig{}};
  DdimOptions ddim;
  ddim.steps = 2, ddim.cfg_scale = 1.5, ddim.eta = 0, ddim.clamp_x0 = 0;
  RoundInput in = test::tiny_round_input(16);
  in.prefix = torch::randn({2, 3, 12});
  auto run = [&](const at::Tensor& rows) {
    in.partner_rows = rows;
    at::Generator gen = at::detail::createCPUGenerator(9);
    return sample_round(model, schedule, Prediction::kX0, nullptr, ddim, in, gen);
  };
  auto by_hand = [&](bool swapped) {
    torch::NoGradGuard g;
    at::Generator hand = at::detail::createCPUGenerator(9);
    at::Tensor x = torch::randn({2, 16, 12}, hand, torch::kFloat32), x0;
    const auto ts = ddim_timesteps(schedule.steps(), ddim.steps);
    const at::Tensor none;
    const at::Tensor drop =
        torch::cat({torch::zeros({2}, torch::kBool), torch::ones({2}, torch::kBool)});
    auto two = [](const at::Tensor& v) { return torch::cat({v, v}); };
    for (size_t i = 0; i < ts.size(); ++i) {
      const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
      const auto tv = torch::full({2}, t, torch::kLong);
      x.narrow(1, 0, 3).copy_(
          schedule.q_sample(in.prefix, tv, torch::randn({2, 3, 12}, hand, torch::kFloat32)));
      const at::Tensor px = swapped ? x.flip(0) : torch::full_like(x, NAN);
      auto both = model(two(x), two(tv), two(in.audio_self), two(in.audio_partner), two(in.state),
                        drop, drop, none, none, none, none, two(px));
      auto out = 1.5 * both.narrow(0, 0, 2) - 0.5 * both.narrow(0, 2, 2);
      Denoised den = from_prediction(schedule, Prediction::kX0, x, tv, out);
      x0 = den.x0;
      x0.narrow(1, 0, 3).copy_(in.prefix);
      x = schedule.ddim_step(x0, den.eps, t, t_prev, 0.0);
    }
    return x0;
  };
  const at::Tensor paired = run(at::Tensor());
  EXPECT_TRUE(torch::allclose(paired, by_hand(true), 1e-5, 1e-6));
  EXPECT_TRUE(torch::equal(paired, run(torch::tensor({1, 0}, torch::kLong))));
  const at::Tensor alone = run(torch::tensor({-1, -1}, torch::kLong));
  EXPECT_TRUE(torch::allclose(alone, by_hand(false), 1e-5, 1e-6));
  EXPECT_GT((paired - alone).abs().max().item<float>(), 1e-3);
}

// A partner-motion (and self-conditioned) model trains, loads from its checkpoint with the
// front end's extra columns, and generates finite motion over several rounds.
TEST(PartnerMotion, APartnerMotionModelTrainsAndGenerates) {
  at::set_num_threads(1);
  test::TempDir dir;
  Config c = test::tiny_training_config(dir, 3, 0.34);
  c.model.partner_motion = true;
  c.model.self_condition = true;
  test::preprocess_and_train(c);
  test::expect_generates_finite_motion(c, dir);
}

}  // namespace
}  // namespace sa
