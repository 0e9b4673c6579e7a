#include "train/trainer.h"

#include <ATen/autocast_mode.h>
#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/audio/audio_features.h"
#include "data/motion/joint_sets.h"
#include "train/checkpoint.h"
#include "train/clip_energy.h"
#include "train/fused_adamw.h"
#include "train/losses.h"
#include "train/lr_schedule.h"
#include "train/step_draws.h"
#include "train/tensorboard/event_writer.h"
#include "train/training_curve.h"

namespace fs = std::filesystem;

namespace sa {

uint64_t step_seed(int64_t seed, int64_t step) {
  // splitmix64 of the pair.
  uint64_t z =
      static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(step) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<int64_t> sample_batch(const std::vector<int64_t>& pool, int count, uint64_t seed) {
  std::vector<int64_t> perm = pool, out;
  std::mt19937_64 rng(seed);
  const size_t n = perm.size();
  for (int i = 0; i < count; ++i) {
    size_t k = static_cast<size_t>(i) % n;
    if (k == 0) std::shuffle(perm.begin(), perm.end(), rng);
    out.push_back(perm[k]);
  }
  return out;
}

std::string expected_audio_features(const Config& c) {
  return audio_feature_settings(audio_feature_options(c.audio, c.data.fps));
}

namespace {

// The diffusion loss of one batch (in the prediction's own target space, min-SNR weighted when
// min_snr_gamma > 0) plus, with `aux`, the auxiliary losses on the implied clean motion.
struct BatchLoss {
  at::Tensor total;
  double diffusion = 0;
  std::map<std::string, double> aux;
};

struct StepLoss {
  double loss = 0;  // the mean over the ranks
  BatchLoss parts;  // this rank's
};

BatchLoss batch_loss(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                     const TrainBatch& b, const StepDraws& d, const at::Device& device, bool drop,
                     double min_snr_gamma, const AuxLossContext* aux, const TrainConfig& tc) {
  auto x0 = b.motion.to(device), noise = d.noise.to(device), t = d.t.to(device);
  auto x_t = schedule.q_sample(x0, t, noise);
  // model.prefix_condition: the clips drawn for it hold their first frames clean, as a round's
  // known frames reach the sampler, and the network is told how many.
  at::Tensor known;
  if (model->prefix_conditioned() && d.known.defined()) {
    known = d.known.to(device);
    x_t = torch::where(known_mask(known, x_t.size(1)) > 0, x0, x_t);
  }
  at::Tensor place = b.partner;
  if (place.defined() && drop)
    place = torch::where(d.drop_place.view({-1, 1}), torch::full_like(place, NAN), place);
  // model.energy_condition: the clip's own energy, NaN where dropped.
  at::Tensor energy;
  if (model->condition()->has_energy()) {
    energy = model->condition()->energy_of(x0);
    if (drop)
      energy = torch::where(d.drop_energy.to(device), torch::full_like(energy, NAN), energy);
  }
  // model.partner_motion: the partner's clip noised to the same step with its own draw (its
  // known frames clean too), NaN rows where it has none or it is dropped.
  at::Tensor partner_x;
  if (model->partner_motion_conditioned() && b.partner_motion.defined()) {
    const auto pm = b.partner_motion.to(device);
    partner_x = schedule.q_sample(pm, t, d.partner_noise.to(device));
    if (known.defined())
      partner_x = torch::where(known_mask(known, x_t.size(1)) > 0, pm, partner_x);
    at::Tensor given = b.has_partner_motion.to(device);
    if (drop) given = given & ~d.drop_partner_motion.to(device);
    partner_x = torch::where(given.view({-1, 1, 1}), partner_x, torch::full_like(partner_x, NAN));
  }
  const auto audio_self = b.audio_self.to(device), audio_partner = b.audio_partner.to(device),
             state = b.state.to(device);
  const auto drop_self = drop ? d.drop_self.to(device) : at::Tensor(),
             drop_partner = drop ? d.drop_partner.to(device) : at::Tensor();
  if (place.defined()) place = place.to(device);
  // model.self_condition: the samples drawn for it read the network's own estimate from a first
  // pass without gradients over those samples alone, the others zeros (the sampler's first
  // step). The validation loss (no dropouts) gives every sample the estimate, as the sampler's
  // later steps do.
  at::Tensor x0_self;
  if (model->self_conditioned()) {
    torch::NoGradGuard no_grad;
    at::Tensor rows;  // undefined: every sample
    if (drop) rows = d.self_condition.to(device).nonzero().view({-1});
    auto pick = [&](const at::Tensor& q) {
      return !rows.defined() || !q.defined() ? q : q.index_select(0, rows);
    };
    if (rows.defined() && rows.numel() == 0) {
      x0_self = torch::zeros_like(x_t);
    } else {
      auto xr = pick(x_t), tr = pick(t);
      auto first = model(xr, tr, pick(audio_self), pick(audio_partner), pick(state),
                         pick(drop_self), pick(drop_partner), pick(place), pick(energy),
                         at::Tensor(), pick(known), pick(partner_x));
      auto est = from_prediction(schedule, prediction, xr, tr, first).x0;
      x0_self = rows.defined() ? torch::zeros_like(x_t).index_copy_(0, rows, est) : est;
    }
  }
  auto out = model(x_t, t, audio_self, audio_partner, state, drop_self, drop_partner, place, energy,
                   x0_self, known, partner_x);
  auto target = prediction_target(schedule, prediction, x0, noise, t);
  auto per_sample = (out - target).pow(2).mean({1, 2});  // [B]
  auto w = min_snr_weights(schedule, prediction, t, min_snr_gamma);
  BatchLoss r;
  r.total = (per_sample * w).mean();
  r.diffusion = per_sample.mean().item<double>();
  if (aux) {
    AuxLosses a =
        aux_losses(from_prediction(schedule, prediction, x_t, t, out).x0, x0, *aux, tc, t);
    r.total = r.total + a.total;
    r.aux = a.values;
  }
  return r;
}

// Reads metrics.jsonl, keeping only lines up to `step` (a resumed run redoes what came later).
std::vector<nlohmann::json> read_metrics(const std::string& path, int64_t up_to) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    try {
      auto j = nlohmann::json::parse(line);
      if (j.value("step", int64_t{0}) <= up_to) out.push_back(j);
    } catch (const nlohmann::json::exception&) {
      // a line cut by a kill: dropped
    }
  }
  return out;
}

void write_metrics_and_curve(const std::string& run_dir,
                             const std::vector<nlohmann::json>& metrics) {
  std::string text;
  std::vector<CurvePoint> loss, val;
  for (const auto& m : metrics) {
    text += m.dump() + "\n";
    if (m.contains("loss")) loss.push_back({m["step"].get<double>(), m["loss"].get<double>()});
    if (m.contains("val_loss"))
      val.push_back({m["step"].get<double>(), m["val_loss"].get<double>()});
  }
  write_file_atomic(run_dir + "/metrics.jsonl", text);
  draw_training_curve(run_dir + "/training_curve.png", loss, val);
}

}  // namespace

double denoising_loss(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                      const ClipDataset& data, const std::vector<int64_t>& indices, int batch_size,
                      int batches, int64_t seed, const at::Device& device) {
  if (indices.empty()) return -1;
  torch::NoGradGuard no_grad;
  bool was_training = model->is_training();
  model->eval();
  const StoreMeta& m = data.meta();
  double total = 0;
  int count = 0;
  for (int b = 0; b < batches; ++b) {
    std::vector<int64_t> idx;
    for (int i = 0; i < batch_size; ++i)
      idx.push_back(indices[(static_cast<size_t>(b) * batch_size + i) % indices.size()]);
    DropoutRates rates;
    rates.partner_motion = model->partner_motion_conditioned();
    StepDraws d = draw_step(step_seed(seed, 1'000'000'000 + b), batch_size, m.clip_frames,
                            m.motion_dim, schedule.steps(), rates);
    total += batch_loss(model, schedule, prediction, data.batch(idx, rates.partner_motion), d,
                        device, false, 0, nullptr, TrainConfig{})
                 .diffusion;
    ++count;
    if (static_cast<size_t>((b + 1) * batch_size) >= indices.size()) break;
  }
  if (was_training) model->train();
  return total / count;
}

namespace {

// The store's audio features and clip length against what the config asks.
void check_store_fits_config(const Config& cfg, const StoreMeta& meta) {
  const std::string expected = expected_audio_features(cfg);
  if (meta.audio_features != expected) {
    throw InputError(
        fmt::format("{}: holds audio features '{}', but the config asks for '{}' (audio.*)",
                    cfg.data.store, meta.audio_features, expected));
  }
  if (meta.clip_frames > cfg.model.max_frames) {
    throw ConfigError(fmt::format("{}: model.max_frames: {} is below the store's clip length {}",
                                  cfg.source_file, cfg.model.max_frames, meta.clip_frames));
  }
}

// Each rank's CUDA device when there is one (runtime.device not cpu), else the CPU.
at::Device training_device(const Config& cfg, const Distributed& dist) {
  if (!torch::cuda::is_available() || cfg.runtime.device == "cpu") return at::Device(at::kCPU);
  return at::Device(at::kCUDA, dist.rank() % std::max<int64_t>(1, torch::cuda::device_count()));
}

// train.amp: bfloat16 autocast on CUDA; on the CPU a warning and float32.
bool mixed_precision(const TrainConfig& tc, bool cuda) {
  if (tc.amp && !cuda)
    log::warn("train.amp: mixed precision needs a CUDA device; training in float32");
  if (!tc.amp || !cuda) return false;
  at::autocast::set_autocast_gpu_dtype(at::kBFloat16);
  return true;
}

// The model, its optimiser and (train.ema > 0) its EMA copy, on the training device.
struct TrainedWeights {
  TrainedWeights(const DenoiserOptions& options, const TrainConfig& tc, const at::Device& device)
      : model(options),
        optimizer((model->to(device), model->parameters()),
                  torch::optim::AdamWOptions(tc.lr).weight_decay(tc.weight_decay)) {
    if (tc.ema <= 0) return;
    ema.emplace(options);
    (*ema)->to(device);
    torch::NoGradGuard g;
    auto src = model->parameters();
    auto dst = (*ema)->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  void update_ema(double decay) {
    if (!ema) return;
    torch::NoGradGuard g;
    auto src = model->parameters();
    auto dst = (*ema)->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].mul_(decay).add_(src[i], 1 - decay);
  }
  Denoiser* ema_or_null() { return ema ? &*ema : nullptr; }

  Denoiser model;
  FusedAdamW optimizer;
  std::optional<Denoiser> ema;
};

// What the auxiliary losses need (the skeleton, the normalisation, the feet), when any is on.
std::optional<AuxLossContext> aux_context(const Config& cfg, const ClipDataset& data,
                                          const at::Device& device) {
  if (!any_aux_loss(cfg.train)) return std::nullopt;
  AuxLossContext aux;
  aux.skeleton = store_skeleton(data.meta());
  aux.mean = data.mean().to(device);
  aux.std = data.std().to(device);
  aux.fps = data.meta().fps;
  if (cfg.train.loss_foot > 0 || cfg.train.loss_floor > 0) {
    JointSets js = joint_sets(aux.skeleton, cfg.data.mirror_pairs);
    if (cfg.train.loss_foot > 0) aux.foot[0] = js.foot[0], aux.foot[1] = js.foot[1];
    if (cfg.train.loss_floor > 0) set_foot_points(aux, {js.foot[0], js.foot[1]});
  }
  if (cfg.train.loss_head > 0 || cfg.train.loss_head_velocity > 0)
    aux.head = head_joint(aux.skeleton);
  return aux;
}

// At most `most` of `idx`, evenly spaced (all of them when they are fewer).
std::vector<int64_t> evenly_spaced(const std::vector<int64_t>& idx, size_t most) {
  const size_t stride = std::max<size_t>(1, (idx.size() + most - 1) / most);
  std::vector<int64_t> out;
  for (size_t i = 0; i < idx.size(); i += stride) out.push_back(idx[i]);
  return out;
}

// model.audio_norm: each audio column's mean and std over the train split's clips (their self
// streams: every person is someone's self), from at most 4096 clips evenly spaced.
std::pair<at::Tensor, at::Tensor> audio_statistics(const ClipDataset& data,
                                                   const std::vector<int64_t>& train_idx) {
  const std::vector<int64_t> idx = evenly_spaced(train_idx, 4096);
  at::Tensor sum, squares;
  int64_t rows = 0;
  for (size_t i = 0; i < idx.size(); i += 256) {
    std::vector<int64_t> chunk(idx.begin() + i, idx.begin() + std::min(idx.size(), i + 256));
    at::Tensor a = data.batch(chunk).audio_self.to(torch::kFloat64);
    a = a.reshape({-1, a.size(-1)});
    sum = sum.defined() ? sum + a.sum(0) : a.sum(0);
    squares = squares.defined() ? squares + a.pow(2).sum(0) : a.pow(2).sum(0);
    rows += a.size(0);
  }
  at::Tensor mean = sum / double(rows);
  at::Tensor std = (squares / double(rows) - mean.pow(2)).clamp_min(0).sqrt();
  log::info(
      "audio condition standardised per column (model.audio_norm): {} columns over {} "
      "frames of {} training clips; std {:.3g} to {:.3g}",
      mean.numel(), rows, idx.size(), std.min().item<double>(), std.max().item<double>());
  return {mean.to(torch::kFloat32), std.to(torch::kFloat32)};
}

// One optimiser step on the global batch of step `step`: this rank's share forward and
// backward, the gradients and the loss averaged over the ranks, clipped, applied, the EMA
// updated. Returns the ranks' mean loss and this rank's parts of it.
StepLoss train_step(TrainedWeights& w, const Diffusion& diffusion, const ClipDataset& data,
                    const std::vector<int64_t>& train_idx, int64_t run_seed, int64_t step,
                    double lr, Distributed& dist, const at::Device& device, bool amp,
                    const AuxLossContext* aux, const TrainConfig& tc) {
  const StoreMeta& meta = data.meta();
  const int B = tc.batch_size, global = B * dist.world();
  const uint64_t seed = step_seed(run_seed, step);
  std::vector<int64_t> all = sample_batch(train_idx, global, seed);
  std::vector<int64_t> mine(all.begin() + dist.rank() * B, all.begin() + (dist.rank() + 1) * B);
  StepDraws d =
      draw_step(seed, global, meta.clip_frames, meta.motion_dim, diffusion.schedule.steps(),
                DropoutRates{tc.cond_dropout, tc.partner_dropout, tc.cond_dropout_both,
                             w.model->condition()->has_energy() ? tc.energy_dropout : 0.0,
                             w.model->self_conditioned() ? tc.self_condition_rate : 0.0,
                             w.model->prefix_conditioned() ? tc.prefix_rate : 0.0,
                             w.model->partner_motion_conditioned(), tc.partner_motion_dropout,
                             tc.low_t_share, tc.low_t_max});
  auto slice = [&](const at::Tensor& x) { return x.narrow(0, dist.rank() * B, B); };
  StepDraws local{
      slice(d.t),          slice(d.noise),       slice(d.drop_self),      slice(d.drop_partner),
      slice(d.drop_place), slice(d.drop_energy), slice(d.self_condition), slice(d.known)};
  if (d.partner_noise.defined()) {
    local.partner_noise = slice(d.partner_noise);
    local.drop_partner_motion = slice(d.drop_partner_motion);
  }
  torch::manual_seed(seed);  // dropout inside the model
  for (auto& group : w.optimizer.param_groups())
    static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  if (amp) at::autocast::set_enabled(true);
  StepLoss r{0, batch_loss(w.model, diffusion.schedule, diffusion.prediction,
                           data.batch(mine, w.model->partner_motion_conditioned()), local, device,
                           true, tc.min_snr_gamma, aux, tc)};
  double value = r.parts.total.item<double>();
  if (amp) {
    at::autocast::set_enabled(false);
    at::autocast::clear_cache();
  }
  w.optimizer.zero_grad();
  r.parts.total.backward();
  r.parts.total = at::Tensor();
  std::vector<at::Tensor> grads;
  for (auto& p : w.model->parameters()) {
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    grads.push_back(p.grad());
  }
  dist.average(grads);
  auto mean_loss = torch::tensor(value);
  dist.average({mean_loss});
  r.loss = mean_loss.item<double>();
  if (!std::isfinite(r.loss)) {
    throw std::runtime_error(fmt::format(
        "train: the loss is {} at step {}; lower train.lr or check the store", r.loss, step + 1));
  }
  if (tc.grad_clip > 0) torch::nn::utils::clip_grad_norm_(w.model->parameters(), tc.grad_clip);
  w.optimizer.step();
  w.update_ema(tc.ema);
  return r;
}

// The checkpoint's meta for this run (its step set at each save).
CheckpointMeta run_checkpoint_meta(const Config& cfg, const ClipDataset& data) {
  const StoreMeta& meta = data.meta();
  CheckpointMeta c{
      0, meta.motion_dim, meta.audio_dim, dump_config(cfg), meta.audio_features, meta, {}, {}};
  c.motion_mean.assign(data.mean().data_ptr<float>(),
                       data.mean().data_ptr<float>() + data.mean().numel());
  c.motion_std.assign(data.std().data_ptr<float>(),
                      data.std().data_ptr<float>() + data.std().numel());
  return c;
}

// --resume: the step of `last` (its weights, optimiser, EMA and RNG states restored), or 0.
int64_t resume_step(const Config& cfg, const std::string& last, const StoreMeta& store,
                    TrainedWeights& w) {
  if (!fs::exists(last)) {
    log::info("--resume: no checkpoint in {}; starting at step 0",
              fs::path(last).parent_path().string());
    return 0;
  }
  auto archive = open_checkpoint(last);
  CheckpointMeta m = read_checkpoint_meta(archive, last);
  check_checkpoint_fits_store(m, last, store, cfg.data.store);
  restore_checkpoint(archive, last, w.model, &w.optimizer, w.ema_or_null());
  log::info("resumed from {} at step {}", last, m.step);
  return m.step;
}

// A metrics line as a TensorBoard event: every number but the step and the time a scalar.
void log_event(tensorboard::EventWriter& tb, const nlohmann::json& line) {
  std::vector<std::pair<std::string, double>> values;
  for (const auto& [k, v] : line.items())
    if (k != "step" && k != "wall_time" && v.is_number()) values.emplace_back(k, v.get<double>());
  tb.scalars(line["step"].get<int64_t>(), line.value("wall_time", tensorboard::wall_time_now()),
             values);
}

// The resolved config as Markdown (a code block: four spaces before each line).
std::string config_markdown(const Config& cfg) {
  std::string out, text = dump_config(cfg);
  for (size_t at = 0; at < text.size();) {
    const size_t end = std::min(text.find('\n', at), text.size());
    out += "    " + text.substr(at, end - at) + "\n";
    at = end + 1;
  }
  return out;
}

// The logged means over the steps since the last metrics line.
struct LogWindow {
  void add(double loss, const BatchLoss& bl) {
    total += loss;
    diffusion += bl.diffusion;
    for (const auto& [k, v] : bl.aux) aux[k] += v;
    ++steps;
  }
  // The metrics line at `step`.
  nlohmann::json line(int64_t step, double lr, int global_batch) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json j = {{"step", step},
                        {"wall_time", tensorboard::wall_time_now()},
                        {"loss", total / steps},
                        {"loss_diffusion", diffusion / steps},
                        {"lr", lr},
                        {"samples_per_s", secs > 0 ? steps * global_batch / secs : 0.0}};
    for (const auto& [k, v] : aux) j["loss_" + k] = v / steps;
    return j;
  }
  void reset() { *this = LogWindow{}; }

  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int64_t steps = 0;
  double total = 0, diffusion = 0;
  std::map<std::string, double> aux;
};

// train.epochs > 0: that many passes over the train split, else train.steps.
int64_t total_steps_of(const TrainConfig& t, size_t train_clips, int global_batch) {
  return t.epochs > 0 ? (int64_t(t.epochs) * int64_t(train_clips) + global_batch - 1) / global_batch
                      : t.steps;
}

// model.audio_norm: each audio column's mean and std over the training clips, in the model and
// its EMA (a resumed run's checkpoint restores the same values).
void set_audio_norm(TrainedWeights& w, const ClipDataset& data,
                    const std::vector<int64_t>& train_idx) {
  auto [mean, std] = audio_statistics(data, train_idx);
  w.model->set_audio_normalisation(mean, std);
  if (w.ema) (*w.ema)->set_audio_normalisation(mean, std);
}

// model.energy_condition: the channels the clip energy reads and the training clips' energies
// (at most 4096, evenly spaced), in the model and its EMA.
void set_energy_condition(TrainedWeights& w, const ClipDataset& data,
                          const std::vector<int64_t>& train_idx, const Config& cfg) {
  const at::Tensor weights =
      energy_channel_weights(store_skeleton(data.meta()), data.std(), cfg.data.mirror_pairs);
  const std::vector<int64_t> idx = evenly_spaced(train_idx, 4096);
  const at::Tensor e = clip_energies(data, idx, weights);
  for (Denoiser* m : {&w.model, w.ema_or_null()}) {
    if (!m) continue;
    (*m)->condition()->set_energy_channels(weights);
    (*m)->condition()->set_energy_distribution(e);
  }
  auto q = torch::quantile(e, torch::tensor({0.1, 0.5, 0.9}, torch::kFloat64).to(e.dtype()));
  log::info(
      "motion energy condition (model.energy_condition): {} arm channels, {} training "
      "clips; log energy p10 {:.2f}, p50 {:.2f}, p90 {:.2f}",
      (weights != 0).sum().item<int64_t>(), idx.size(), q[0].item<double>(), q[1].item<double>(),
      q[2].item<double>());
}

// TensorBoard: the log written again, whole, from the lines kept (a resumed run redoes the rest).
void open_tensorboard(std::optional<tensorboard::EventWriter>& tb, const Config& cfg,
                      const std::string& run_dir, const std::vector<nlohmann::json>& lines) {
  tb.emplace(run_dir + "/tb");
  tb->text(0, tensorboard::wall_time_now(), "config", config_markdown(cfg));
  for (const auto& line : lines) log_event(*tb, line);
  log::info("TensorBoard events: {}{} (tensorboard --logdir {})", tb->path(),
            tb->removed() ? fmt::format(", replacing {} earlier file(s)", tb->removed()) : "",
            run_dir + "/tb");
}

}  // namespace

TrainResult train_model(const Config& cfg, const std::string& run_dir, const TrainOptions& options,
                        Distributed& dist) {
  if (cfg.data.store.empty()) throw ConfigError(cfg.source_file + ": data.store: is required");
  ClipDataset data(cfg.data.store, cfg.train.cache_mb, cfg.train.normalisation,
                   cfg.train.std_floor);
  const StoreMeta& meta = data.meta();
  check_store_fits_config(cfg, meta);
  const Diffusion diffusion(cfg.diffusion);
  const at::Device device = training_device(cfg, dist);
  const bool cuda = device.is_cuda();
  std::vector<int64_t> train_idx = data.indices("train"), val_idx = data.indices("val");
  if (train_idx.empty()) throw InputError(cfg.data.store + ": no clips in the train split");
  const int B = cfg.train.batch_size, global = B * dist.world();
  const int64_t total_steps = total_steps_of(cfg.train, train_idx.size(), global);

  torch::manual_seed(static_cast<uint64_t>(cfg.runtime.seed));  // the initial weights
  TrainedWeights w(DenoiserOptions{meta.motion_dim, meta.audio_dim, cfg.model}, cfg.train, device);
  if (cfg.model.audio_norm) set_audio_norm(w, data, train_idx);
  if (cfg.model.energy_condition) set_energy_condition(w, data, train_idx, cfg);
  const std::optional<AuxLossContext> aux = aux_context(cfg, data, device);
  const bool amp = mixed_precision(cfg.train, cuda);
  const std::string ckpt_dir = run_dir + "/checkpoints", last = ckpt_dir + "/last.pt";
  int64_t step = options.resume ? resume_step(cfg, last, meta, w) : 0;
  std::vector<nlohmann::json> metrics = read_metrics(run_dir + "/metrics.jsonl", step);
  if (!options.resume) metrics.clear();
  std::optional<tensorboard::EventWriter> tb;
  if (cfg.train.tensorboard && dist.main()) open_tensorboard(tb, cfg, run_dir, metrics);
  log::info("training {} parameters for {} steps (batch {} x {} ranks) on {}; predicting {}{}",
            parameter_count(*w.model), total_steps, B, dist.world(), cuda ? "cuda" : "cpu",
            prediction_name(diffusion.prediction), aux ? " with auxiliary losses" : "");

  CheckpointMeta cmeta = run_checkpoint_meta(cfg, data);
  auto checkpoint = [&](int64_t at_step) {
    if (!dist.main()) return;
    cmeta.step = at_step;
    std::string named = fmt::format("{}/step_{:06}.pt", ckpt_dir, at_step);
    // last.pt first: --resume reads it, and a kill between the two writes must not leave the
    // newest step only in the named file (the first checkpoint's kill left no last.pt at all).
    save_checkpoint(last, cmeta, w.model, w.optimizer, w.ema_or_null());
    save_checkpoint(named, cmeta, w.model, w.optimizer, w.ema_or_null());
    write_metrics_and_curve(run_dir, metrics);
  };

  TrainResult result;
  w.model->train();
  Progress progress("train", total_steps, "steps");
  progress.advance(step);
  LogWindow window;
  for (; step < total_steps; ++step) {
    const double lr = learning_rate(cfg.train, step, total_steps);
    const StepLoss sl = train_step(w, diffusion, data, train_idx, cfg.runtime.seed, step, lr, dist,
                                   device, amp, aux ? &*aux : nullptr, cfg.train);
    const double value = sl.loss;
    window.add(value, sl.parts);
    const int64_t done = step + 1;
    const bool last_step = done == total_steps;
    if (done % cfg.train.log_every == 0 || last_step) {
      nlohmann::json line = window.line(done, lr, global);
      if ((cfg.train.val_every > 0 && done % cfg.train.val_every == 0) || last_step) {
        double v = denoising_loss(w.model, diffusion.schedule, diffusion.prediction, data, val_idx,
                                  B, cfg.train.val_batches, cfg.runtime.seed, device);
        if (v >= 0) line["val_loss"] = v, result.val_loss = v;
      }
      metrics.push_back(line);
      if (dist.main()) {
        std::ofstream(run_dir + "/metrics.jsonl", std::ios::app) << line.dump() << "\n";
        if (tb) log_event(*tb, line);
      }
      window.reset();
    }
    result.final_loss = value;
    progress.advance(1, fmt::format("loss {:.4f}", value));
    if (done % cfg.train.checkpoint_every == 0 || last_step) checkpoint(done);
  }
  if (!fs::exists(last)) checkpoint(step);  // e.g. train.steps = 0: the untrained weights
  progress.finish();
  dist.barrier();
  result.steps = step;
  result.last_checkpoint = last;
  return result;
}

}  // namespace sa
