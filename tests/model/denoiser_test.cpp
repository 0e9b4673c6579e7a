#include "model/denoiser.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "model/adaln_block.h"
#include "model/condition_encoder.h"

namespace sa {
namespace {

ModelConfig tiny() {
  ModelConfig m;
  m.hidden = 32;
  m.blocks = 2;
  m.heads = 4;
  m.ff_mult = 2;
  return m;
}

// Zero-initialised layers (the output, every AdaLN modulation, and `also`) made live, so the
// condition reaches the prediction.
void make_live(Denoiser& d, const char* also = nullptr) {
  torch::NoGradGuard g;
  for (auto& p : d->named_parameters())
    if (p.key().find("final_out") != std::string::npos ||
        p.key().find("modulation") != std::string::npos ||
        (also && p.key().find(also) != std::string::npos))
      p.value().normal_(0, 0.1);
}

// `d` (motion 21, audio 10, model `m`) saved and loaded into a fresh module.
Denoiser saved_and_loaded(Denoiser& d, const ModelConfig& m) {
  std::stringstream buffer;
  {
    torch::serialize::OutputArchive out;
    d->save(out);
    out.save_to(buffer);
  }
  Denoiser e(DenoiserOptions{21, 10, m});
  torch::serialize::InputArchive in;
  in.load_from(buffer);
  e->load(in);
  return e;
}

TEST(AdaLNZero, UntrainedBlockIsTheIdentity) {
  torch::manual_seed(0);
  AdaLNZeroBlock block(AdaLNBlockOptions{32, 4, 2, 0.0});
  auto x = torch::randn({2, 7, 32}), c = torch::randn({2, 7, 32});
  EXPECT_TRUE(torch::equal(block(x, c), x));
  // Once the modulation is not zero, it is not.
  torch::NoGradGuard g;
  for (auto& p : block->named_parameters()) {
    if (p.key().rfind("modulation", 0) == 0) p.value().normal_(0, 0.1);
  }
  EXPECT_GT((block(x, c) - x).abs().max().item<float>(), 1e-3);
}

TEST(Denoiser, UntrainedPredictsZeroNoiseAndShapesHold) {
  Denoiser d(DenoiserOptions{21, 10, tiny()});
  auto x = torch::randn({3, 150, 21});
  auto t = torch::tensor({0, 500, 999}, torch::kLong);
  auto a = torch::randn({3, 150, 10}), b = torch::randn({3, 150, 10});
  auto s = torch::zeros({3, 150}, torch::kLong);
  auto eps = d(x, t, a, b, s);
  EXPECT_EQ(eps.sizes(), x.sizes());
  EXPECT_EQ(eps.abs().max().item<float>(), 0.0f);  // zero-initialised output layer
}

TEST(Denoiser, TheOutputLayerOverFramesSeesOnlyItsNeighbours) {
  ModelConfig m = tiny();
  m.output_kernel = 5;
  Denoiser d(DenoiserOptions{21, 10, m});
  auto x = torch::randn({1, 40, 21});
  auto t = torch::tensor({300}, torch::kLong);
  auto a = torch::randn({1, 40, 10}), b = torch::randn({1, 40, 10});
  auto s = torch::zeros({1, 40}, torch::kLong);
  EXPECT_EQ(d(x, t, a, b, s).abs().max().item<float>(), 0.0f);  // zero-initialised too
  // The layer's weight reads 5 frames of the hidden features.
  for (auto& p : d->named_parameters())
    if (p.key() == "final_out.weight") EXPECT_EQ(p.value().size(1), 5 * m.hidden);
  // Without blocks (no attention mixing every frame) the receptive field is the front end's
  // two kernel-3 convolutions (+-2 frames) and the output layer's (+-2 more): a change of the
  // input at frame 20 reaches frames 16..24 with output_kernel 5, 18..22 with 1.
  torch::NoGradGuard g;
  for (int kernel : {1, 5}) {
    ModelConfig flat = tiny();
    flat.blocks = 0, flat.output_kernel = kernel;
    Denoiser e(DenoiserOptions{21, 10, flat});
    for (auto& p : e->parameters()) p.normal_(0, 0.2);  // as if trained
    auto x2 = x.clone();
    x2[0][20] += 1;
    auto changed = (e(x2, t, a, b, s) - e(x, t, a, b, s)).abs().sum(-1).squeeze(0);  // [40]
    const int reach = kernel == 5 ? 4 : 2;
    for (int f = 0; f < 40; ++f)
      EXPECT_EQ(changed[f].item<float>() > 0, std::abs(f - 20) <= reach) << kernel << " " << f;
  }
}

TEST(Denoiser, DroppedAudioIsReplacedByTheNullEmbedding) {
  torch::manual_seed(3);
  Denoiser d(DenoiserOptions{21, 10, tiny()});
  torch::NoGradGuard g;
  for (auto& p : d->parameters()) p.normal_(0, 0.2);  // as if trained
  auto x = torch::randn({2, 30, 21});
  auto t = torch::tensor({100, 700}, torch::kLong);
  auto s = torch::ones({2, 30}, torch::kLong);
  auto a1 = torch::randn({2, 30, 10}), a2 = torch::randn({2, 30, 10}),
       p = torch::randn({2, 30, 10});
  auto drop = torch::ones({2}, torch::kBool), keep = torch::zeros({2}, torch::kBool);
  EXPECT_TRUE(torch::allclose(d(x, t, a1, p, s, drop, keep), d(x, t, a2, p, s, drop, keep)));
  EXPECT_FALSE(torch::allclose(d(x, t, a1, p, s, keep, keep), d(x, t, a2, p, s, keep, keep)));
  // The partner stream is dropped on its own.
  EXPECT_TRUE(torch::allclose(d(x, t, p, a1, s, keep, drop), d(x, t, p, a2, s, keep, drop)));
  // The motion state conditions the output.
  EXPECT_FALSE(torch::allclose(d(x, t, a1, p, s), d(x, t, a1, p, torch::zeros_like(s))));
}

TEST(Denoiser, PaperConfigurationSize) {
  ModelConfig paper;  // the defaults: 6 blocks, 8 heads, hidden 1280
  Denoiser d(DenoiserOptions{3 * 48 + 6, 1024, paper});
  int64_t n = parameter_count(*d);
  EXPECT_GT(n, 100'000'000);  // each block alone holds 6H^2 (modulation) + 12H^2 (attention, FF)
  EXPECT_LT(n, 200'000'000);
}

// model.partner_condition: the partner's place reaches the prediction; an unknown place (a
// NaN row, or no tensor) is the learned null, the same for both; the features are direction
// and distance. Without the option the argument changes nothing.
TEST(Denoiser, ThePartnersPlaceConditionsOnlyWhenAsked) {
  const auto f = partner_position_features(0.0, -1.2);
  EXPECT_FLOAT_EQ(f[0], 0.0f);
  EXPECT_FLOAT_EQ(f[1], -1.0f);
  EXPECT_FLOAT_EQ(f[2], 1.2f);
  ModelConfig m = tiny();
  m.partner_condition = true;
  torch::manual_seed(1);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  make_live(d);
  auto x = torch::randn({2, 20, 21});
  auto t = torch::tensor({300, 300}, torch::kLong);
  auto a = torch::randn({1, 20, 10}).repeat({2, 1, 1}),
       b = torch::randn({1, 20, 10}).repeat({2, 1, 1});
  x = x.narrow(0, 0, 1).repeat({2, 1, 1});
  auto s = torch::zeros({2, 20}, torch::kLong);
  for (auto& p : d->named_parameters())
    if (p.key().find("null_place") != std::string::npos) p.value().normal_(0, 1.0);
  auto place = torch::tensor({f[0], f[1], f[2], 1.0f, 0.0f, 1.0f}).view({2, 3});
  auto out = d(x, t, a, b, s, at::Tensor(), at::Tensor(), place);
  EXPECT_GT((out[0] - out[1]).abs().max().item<float>(), 1e-4);  // left vs ahead
  auto unknown = torch::full({2, 3}, NAN);
  auto u = d(x, t, a, b, s, at::Tensor(), at::Tensor(), unknown), none = d(x, t, a, b, s);
  EXPECT_TRUE(torch::allclose(u, none));
  EXPECT_FALSE(torch::isnan(u).any().item<bool>());
  EXPECT_GT((u[0] - out[0]).abs().max().item<float>(), 1e-4);
  // One known, one unknown: each row as it would be alone.
  auto mixed = d(x, t, a, b, s, at::Tensor(), at::Tensor(),
                 torch::cat({place.narrow(0, 0, 1), unknown.narrow(0, 0, 1)}));
  EXPECT_TRUE(torch::allclose(mixed[0], out[0], 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(mixed[1], u[1], 1e-5, 1e-6));
  // Without the option: no parameters for it, the argument ignored.
  torch::manual_seed(1);
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  for (auto& p : plain->named_parameters())
    EXPECT_EQ(p.key().find("partner_in"), std::string::npos) << p.key();
  make_live(plain);
  EXPECT_TRUE(
      torch::equal(plain(x, t, a, b, s, at::Tensor(), at::Tensor(), place), plain(x, t, a, b, s)));
}

// model.audio_norm: the audio is standardised per column before the condition's MLP, so a model
// given audio a and the statistics (m, s) predicts what it predicts from (a - m) / s with the
// identity's; the statistics are buffers, saved and loaded with the weights, not trained.
TEST(Denoiser, AudioNormStandardisesEachColumnAndTravelsWithTheWeights) {
  ModelConfig m = tiny();
  m.audio_norm = true;
  torch::manual_seed(2);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  make_live(d);
  for (auto& p : d->named_parameters()) EXPECT_EQ(p.key().find("audio_mean"), std::string::npos);
  auto x = torch::randn({2, 20, 21});
  auto t = torch::tensor({300, 700}, torch::kLong);
  auto a = torch::randn({2, 20, 10}), b = torch::randn({2, 20, 10});
  auto s = torch::zeros({2, 20}, torch::kLong);
  const auto identity = d(x, t, a, b, s);  // mean 0, std 1 until set
  auto mean = torch::linspace(-10, 10, 10), std = torch::linspace(0.1, 8, 10);
  std[3] = 0;  // a column constant in training: divided by 1
  d->set_audio_normalisation(mean, std);
  auto shown = [&](const torch::Tensor& z) {
    auto unit = std.clone();
    unit[3] = 1;
    return z * unit + mean;
  };
  EXPECT_TRUE(torch::allclose(d(x, t, shown(a), shown(b), s), identity, 1e-4, 1e-5));
  EXPECT_FALSE(torch::allclose(d(x, t, a, b, s), identity, 1e-3, 1e-3));
  // Saved and loaded with the module.
  Denoiser e = saved_and_loaded(d, m);
  EXPECT_TRUE(torch::allclose(e(x, t, shown(a), shown(b), s), identity, 1e-4, 1e-5));
  // Without the option there is nothing to set.
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  EXPECT_THROW(plain->set_audio_normalisation(mean, std), c10::Error);
}

// A clip's motion energy: the log of the mean absolute frame-to-frame change of the weighted
// channels; the others do not count.
TEST(MotionEnergy, IsTheLogOfTheWeightedChannelsMeanChange) {
  auto motion = torch::zeros({2, 11, 4});
  auto ramp = torch::arange(11, torch::kFloat32);
  motion.select(0, 0).select(1, 1).copy_(0.3 * ramp);   // |change| 0.3 every frame
  motion.select(0, 0).select(1, 2).copy_(-0.1 * ramp);  // 0.1
  motion.select(0, 0).select(1, 0).copy_(50 * ramp);    // not weighted
  motion.select(0, 1).select(1, 3).copy_(9 * ramp);     // person 2 moves only there
  auto w = torch::tensor({0.0f, 1.0f, 1.0f, 0.0f});
  auto e = motion_energy(motion, w);
  EXPECT_NEAR(e[0].item<double>(), std::log(0.2 + 1e-4), 1e-5);
  EXPECT_NEAR(e[1].item<double>(), std::log(1e-4), 1e-4);
}

// model.energy_condition: the energy reaches the prediction; not given (NaN or no tensor) is the
// learned null; its channels and the training clips' distribution are buffers that travel with
// the weights, and energy_at reads the distribution's percentiles.
TEST(Denoiser, TheMotionEnergyConditionsOnlyWhenAsked) {
  ModelConfig m = tiny();
  m.energy_condition = true;
  torch::manual_seed(3);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  make_live(d, "null_energy");
  auto& c = *d->condition();
  ASSERT_TRUE(c.has_energy());
  // 1001 training energies 0, 0.1, ..., 100: the percentiles are 0, 1, ..., 100.
  c.set_energy_distribution(torch::linspace(0, 100, 1001));
  EXPECT_NEAR(c.energy_at(0.0), 0.0, 1e-4);
  EXPECT_NEAR(c.energy_at(0.25), 25.0, 1e-4);
  EXPECT_NEAR(c.energy_at(0.505), 50.5, 1e-4);
  EXPECT_NEAR(c.energy_at(1.0), 100.0, 1e-4);
  EXPECT_NEAR(c.energy_at(7.0), 100.0, 1e-4);  // clamped
  auto w = torch::zeros({21});
  w.narrow(0, 3, 6).fill_(1);
  c.set_energy_channels(w);
  EXPECT_THROW(c.set_energy_channels(torch::ones({20})), c10::Error);
  auto x = torch::randn({1, 20, 21}).repeat({2, 1, 1});
  auto t = torch::tensor({300, 300}, torch::kLong);
  auto a = torch::randn({1, 20, 10}).repeat({2, 1, 1}),
       b = torch::randn({1, 20, 10}).repeat({2, 1, 1});
  auto s = torch::zeros({2, 20}, torch::kLong);
  auto energy = torch::tensor({10.0f, 90.0f});
  const at::Tensor none_t;
  auto out = d(x, t, a, b, s, none_t, none_t, none_t, energy);
  EXPECT_GT((out[0] - out[1]).abs().max().item<float>(), 1e-4);  // still vs moving
  auto none = d(x, t, a, b, s);
  EXPECT_TRUE(
      torch::allclose(d(x, t, a, b, s, none_t, none_t, none_t, torch::full({2}, NAN)), none));
  EXPECT_GT((none[0] - out[0]).abs().max().item<float>(), 1e-4);
  auto mixed = d(x, t, a, b, s, none_t, none_t, none_t, torch::tensor({10.0f, NAN}));
  EXPECT_TRUE(torch::allclose(mixed[0], out[0], 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(mixed[1], none[1], 1e-5, 1e-6));
  // The energy of motion, over the channels set.
  auto motion = torch::zeros({1, 5, 21});
  motion.select(2, 4).copy_(torch::arange(5, torch::kFloat32));
  EXPECT_NEAR(c.energy_of(motion)[0].item<double>(), std::log(1.0 / 6 + 1e-4), 1e-5);
  // Saved and loaded with the module.
  Denoiser e = saved_and_loaded(d, m);
  EXPECT_NEAR(e->condition()->energy_at(0.25), 25.0, 1e-4);
  EXPECT_TRUE(torch::allclose(e(x, t, a, b, s, none_t, none_t, none_t, energy), out));
  EXPECT_TRUE(torch::equal(e->condition()->energy_of(motion), c.energy_of(motion)));
  // Without the option: no parameters for it, the argument ignored, nothing to set.
  torch::manual_seed(3);
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  for (auto& p : plain->named_parameters())
    EXPECT_EQ(p.key().find("energy"), std::string::npos) << p.key();
  EXPECT_FALSE(plain->condition()->has_energy());
  EXPECT_TRUE(
      torch::equal(plain(x, t, a, b, s, none_t, none_t, none_t, energy), plain(x, t, a, b, s)));
  EXPECT_THROW(plain->condition()->energy_at(0.5), c10::Error);
}

// model.self_condition: the front end reads the network's own estimate beside x_t; none given is
// zeros; the estimate enters only through the front end's extra columns; it saves and loads.
TEST(Denoiser, SelfConditioningReadsTheEstimateOnlyWhenAsked) {
  ModelConfig m = tiny();
  m.self_condition = true;
  torch::manual_seed(5);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  make_live(d);
  ASSERT_TRUE(d->self_conditioned());
  const int64_t k = m.cnn_kernel;
  at::Tensor w1;
  for (auto& p : d->named_parameters())
    if (p.key() == "cnn1.weight") w1 = p.value();
  ASSERT_TRUE(w1.defined());
  EXPECT_EQ(w1.size(1), 2 * 21 * k);  // x_t and the estimate, over the kernel's frames
  auto x = torch::randn({2, 20, 21}), est = torch::randn({2, 20, 21});
  auto t = torch::tensor({300, 600}, torch::kLong);
  auto a = torch::randn({2, 20, 10}), b = torch::randn({2, 20, 10});
  auto s = torch::zeros({2, 20}, torch::kLong);
  const at::Tensor none_t;
  auto with = d(x, t, a, b, s, none_t, none_t, none_t, none_t, est), without = d(x, t, a, b, s);
  EXPECT_GT((with - without).abs().max().item<float>(), 1e-4);
  EXPECT_TRUE(torch::equal(d(x, t, a, b, s, none_t, none_t, none_t, none_t, torch::zeros_like(x)),
                           without));
  EXPECT_THROW(d(x, t, a, b, s, none_t, none_t, none_t, none_t, est.narrow(1, 0, 10)), c10::Error);
  // Saved and loaded with the module.
  Denoiser e = saved_and_loaded(d, m);
  EXPECT_TRUE(torch::equal(e(x, t, a, b, s, none_t, none_t, none_t, none_t, est), with));
  // The window's columns are (frame, channel), each frame x_t's 21 then the estimate's 21: with
  // the estimate's columns zeroed the estimate is not read.
  for (int64_t f = 0; f < k; ++f) w1.narrow(1, f * 42 + 21, 21).zero_();
  EXPECT_TRUE(torch::allclose(d(x, t, a, b, s, none_t, none_t, none_t, none_t, est),
                              d(x, t, a, b, s), 1e-6, 1e-7));
  // Without the option: the front end reads x_t alone, the argument ignored.
  torch::manual_seed(5);
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  make_live(plain);
  EXPECT_FALSE(plain->self_conditioned());
  EXPECT_TRUE(torch::equal(plain(x, t, a, b, s, none_t, none_t, none_t, none_t, est),
                           plain(x, t, a, b, s)));
}

// model.x_skip: zero-initialised, the model predicts what the model without it does; with the
// skip's gain set to 1 (bias 1, weights 0) and the output layer at zero, the output is x_t itself;
// the gain travels with the weights, and without the key there is no such layer.
TEST(Denoiser, TheSkipAddsXtTimesItsGain) {
  ModelConfig m = tiny();
  m.x_skip = true;
  torch::manual_seed(3);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::manual_seed(3);
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  torch::NoGradGuard g;
  torch::manual_seed(4);  // the skip's own initial draw is zeroed: the same live weights
  make_live(d);
  torch::manual_seed(4);
  make_live(plain);
  auto x = torch::randn({2, 20, 21});
  auto t = torch::tensor({0, 900}, torch::kLong);
  auto a = torch::randn({2, 20, 10}), b = torch::randn({2, 20, 10});
  auto s = torch::zeros({2, 20}, torch::kLong);
  EXPECT_TRUE(torch::allclose(d(x, t, a, b, s), plain(x, t, a, b, s), 1e-6, 1e-7));
  at::Tensor skip_w, skip_b;
  for (auto& p : d->named_parameters()) {
    if (p.key() == "x_skip.weight") skip_w = p.value();
    if (p.key() == "x_skip.bias") skip_b = p.value();
    if (p.key().find("final_out") != std::string::npos) p.value().zero_();
  }
  ASSERT_TRUE(skip_w.defined() && skip_b.defined());
  EXPECT_EQ(skip_w.sizes(), (at::IntArrayRef{21, 32}));
  skip_b.fill_(1.0);
  EXPECT_TRUE(torch::allclose(d(x, t, a, b, s), x, 1e-6, 1e-7));
  skip_b.fill_(0.5);
  EXPECT_TRUE(torch::allclose(d(x, t, a, b, s), 0.5 * x, 1e-6, 1e-7));
  Denoiser e = saved_and_loaded(d, m);
  EXPECT_TRUE(torch::equal(e(x, t, a, b, s), d(x, t, a, b, s)));
  for (auto& p : plain->named_parameters()) EXPECT_EQ(p.key().find("x_skip"), std::string::npos);
}

}  // namespace
}  // namespace sa
