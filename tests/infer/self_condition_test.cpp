// model.self_condition end to end: the sampler gives the network its own last estimate at every
// step but the first, and a self-conditioned model trains, saves and generates.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "infer/sampler.h"
#include "model/noise_schedule.h"
#include "model/prediction.h"
#include "tests/infer/tiny_training.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

// Three deterministic DDIM steps without guidance, with two known frames, written out: step 0
// reads no estimate (zeros), steps 1 and 2 the network's own x0 of the step before, clamped, not
// the known frames that replace its first two frames.
TEST(SelfCondition, TheSamplerFeedsTheLastStepsEstimate) {
  ModelConfig m = test::tiny_model_config();
  m.self_condition = true;
  torch::manual_seed(2);
  Denoiser model(DenoiserOptions{12, 6, m});
  test::make_live(model);
  model->eval();
  const NoiseSchedule schedule{DiffusionConfig{}};
  DdimOptions ddim;
  ddim.steps = 3, ddim.cfg_scale = 1.0, ddim.eta = 0, ddim.clamp_x0 = 2.0;
  RoundInput in = test::tiny_round_input(16);
  in.prefix = torch::randn({2, 2, 12}) * 3;
  at::Generator gen = at::detail::createCPUGenerator(9);
  const at::Tensor sampled = sample_round(model, schedule, Prediction::kX0, nullptr, ddim, in, gen);

  // By hand, from the same first noise, with (fed) and without (unfed) the estimate.
  enum Fed { kOwn, kNone, kWithKnown };
  auto by_hand = [&](Fed fed) {
    torch::NoGradGuard g;
    at::Generator hand = at::detail::createCPUGenerator(9);
    at::Tensor x = torch::randn({2, 16, 12}, hand, torch::kFloat32), x0, own;
    const auto ts = ddim_timesteps(schedule.steps(), ddim.steps);
    const at::Tensor prefix_in = in.prefix.clamp(-ddim.clamp_x0, ddim.clamp_x0);
    for (size_t i = 0; i < ts.size(); ++i) {
      const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
      const auto tv = torch::full({2}, t, torch::kLong);
      x.narrow(1, 0, 2).copy_(
          schedule.q_sample(prefix_in, tv, torch::randn({2, 2, 12}, hand, torch::kFloat32)));
      const at::Tensor none;
      auto out = model(x, tv, in.audio_self, in.audio_partner, in.state, none, none, none, none,
                       fed == kOwn         ? own
                       : fed == kWithKnown ? x0
                                           : none);
      Denoised den = from_prediction(schedule, Prediction::kX0, x, tv, out);
      own = den.x0.clamp(-ddim.clamp_x0, ddim.clamp_x0);
      x0 = own.clone();
      x0.narrow(1, 0, 2).copy_(in.prefix);
      x = schedule.ddim_step(x0, den.eps, t, t_prev, 0.0);
    }
    return x0;
  };
  EXPECT_TRUE(torch::allclose(sampled, by_hand(kOwn), 1e-5, 1e-6));
  EXPECT_TRUE(torch::equal(sampled.narrow(1, 0, 2), in.prefix));
  EXPECT_GT((sampled - by_hand(kNone)).abs().max().item<float>(), 1e-3);
  EXPECT_GT((sampled - by_hand(kWithKnown)).abs().max().item<float>(), 1e-4);
}

// A self-conditioned model trains (its validation loss reads the estimate), loads from its
// checkpoint with the front end's doubled input, and generates finite motion.
TEST(SelfCondition, ASelfConditionedModelTrainsAndGenerates) {
  at::set_num_threads(1);
  test::TempDir dir;
  Config c = test::tiny_training_config(dir, 3, 0.34);
  c.model.self_condition = true;
  test::preprocess_and_train(c);
  test::expect_generates_finite_motion(c, dir);
}

}  // namespace
}  // namespace sa
