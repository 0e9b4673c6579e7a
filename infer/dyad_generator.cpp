#include "infer/dyad_generator.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/errors.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/audio/audio_features.h"
#include "data/motion/foot_lock.h"
#include "data/motion/ground.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/motion/motion_state.h"
#include "infer/postprocess.h"
#include "infer/root_decode.h"
#include "infer/sampler.h"
#include "model/condition_encoder.h"
#include "scene/world.h"

namespace sa {
namespace {

// Rows [start, start + K) of `f`, with rows past the end copied from `pad`.
at::Tensor window(const FeatureMatrix& f, int64_t start, int64_t K, const Eigen::RowVectorXf& pad) {
  auto out = torch::empty({K, f.cols()});
  for (int64_t k = 0; k < K; ++k) {
    const float* src = start + k < f.rows() ? f.row(start + k).data() : pad.data();
    std::memcpy(out[k].data_ptr<float>(), src, sizeof(float) * f.cols());
  }
  return out;
}

// The quietest frame of the conversation: the silence that pads past the end.
Eigen::RowVectorXf quietest_frame(const FeatureMatrix& audio) {
  Eigen::RowVectorXf silence = Eigen::RowVectorXf::Zero(audio.cols());
  if (audio.rows() > 0) silence = audio.row(0);
  for (int64_t r = 0; r < audio.rows(); ++r) {
    if (audio.row(r).sum() < silence.sum()) silence = audio.row(r);
  }
  return silence;
}

// Each person's motion-state track for the window [K] (the data's own states where given,
// unless a move makes the round walk); `state` becomes the state at the first new frame.
at::Tensor state_track(int& state, const std::vector<int>& track, bool moved,
                       const RoundGeometry& g) {
  auto s = torch::full({g.frames}, state, torch::kLong);
  if (track.empty() || moved) return s;
  auto* d = s.data_ptr<int64_t>();
  for (int k = 0; k < g.frames; ++k) d[k] = track[std::min<size_t>(g.start + k, track.size() - 1)];
  state = static_cast<int>(d[std::min(g.frames - 1, g.first_new)]);
  return s;
}

nlohmann::json round_record(const RoundGeometry& g, int64_t frames, const RoundDirection& d,
                            nlohmann::json agent, const SamplerTiming& timing) {
  auto state = [&](int p) { return motion_state_name(static_cast<MotionState>(d.state[p])); };
  return {{"round", g.round},
          {"start_s", g.start / g.fps},
          {"window", {g.start, g.start + g.frames}},
          {"new_frames", {g.start + g.first_new, std::min<int64_t>(g.start + g.frames, frames)}},
          {"state", {state(0), state(1)}},
          {"signals", d.signals},
          {"constraints", d.constraints_record},
          {"agent", std::move(agent)},
          {"network_s", timing.network_s},
          {"other_s", timing.other_s}};
}

// infer.energy: data: the energy of the person's own motion `features` [frames, D] (unnormalised)
// over the round's window (its frames that the motion has): the mean change of the channels the
// model reads, whose weights are their std, so that this is the energy the model was trained on.
double data_energy(const ConditionEncoderImpl& c, const FeatureMatrix& features,
                   const RoundGeometry& g) {
  const at::Tensor w = c.energy_channels();
  if (features.rows() < 2 || features.cols() != w.numel())
    throw InputError(fmt::format(
        "infer.energy: data needs each person's own motion ({} channels; generate --split), got "
        "{} frames of {}",
        w.numel(), features.rows(), features.cols()));
  const int64_t first = std::clamp<int64_t>(g.start, 0, features.rows() - 2);
  const int64_t n = std::min<int64_t>(g.frames, features.rows() - first);
  at::Tensor x = torch::from_blob(const_cast<float*>(features.row(first).data()),
                                  {1, n, features.cols()}, torch::kFloat32);
  return motion_energy(x, (w != 0).to(torch::kFloat32))[0].item<double>();
}

// model.energy_condition: each person's motion energy for the round [2] (infer.energy; undefined
// for off) and what was given, for the round's record.
at::Tensor round_energy(const ConditionEncoderImpl& c, const EnergyOptions& o, DyadRun& run,
                        const RoundGeometry& g, const StateTracks& tracks, nlohmann::json& record) {
  record = {{"mode", mode_name(o.mode)}};
  if (o.mode == EnergyMode::kOff) return {};
  double q[2], e[2];
  if (o.mode == EnergyMode::kData) {
    for (int p = 0; p < 2; ++p) e[p] = data_energy(c, tracks.motion[p], g);
    record["energy"] = {e[0], e[1]};
    return torch::tensor({e[0], e[1]}, torch::kFloat32);
  }
  for (int p = 0; p < 2; ++p) {
    q[p] = o.quantile;
    if (o.mode == EnergyMode::kDraw) {
      const double n = std::normal_distribution<double>()(run.energy_rng);
      double& g = run.energy_normal[p];
      g = run.round == 0 ? n : o.hold * g + std::sqrt(1 - o.hold * o.hold) * n;
      q[p] = 0.5 * std::erfc(-g / std::sqrt(2.0));
    }
    e[p] = c.energy_at(q[p]);
  }
  record["quantile"] = {q[0], q[1]};
  record["energy"] = {e[0], e[1]};
  return torch::tensor({e[0], e[1]}, torch::kFloat32);
}

// Frame `f` of the conversation in out.motion (frames before out.first_frame are gone).
int local(const GeneratedDyad& out, int64_t f) {
  if (f < out.first_frame)
    throw std::logic_error(
        fmt::format("frame {} was dropped (the motion kept starts at {})", f, out.first_frame));
  return static_cast<int>(f - out.first_frame);
}

}  // namespace

void drop_sent_frames(GeneratedDyad& out, int64_t keep_from) {
  const int drop =
      static_cast<int>(std::clamp<int64_t>(keep_from - out.first_frame, 0, out.motion[0].frames));
  if (drop == 0) return;
  for (Motion& m : out.motion) {
    const ptrdiff_t J = m.joints(), T = m.translated_count();
    m.rotations.erase(m.rotations.begin(), m.rotations.begin() + drop * J);
    m.root_positions.erase(m.root_positions.begin(), m.root_positions.begin() + drop);
    m.translations.erase(m.translations.begin(), m.translations.begin() + drop * T);
    m.frames -= drop;
  }
  out.first_frame += drop;
}

Config generation_config(const Config& trained, const Config& user) {
  Config c = user;
  c.model = trained.model;
  c.diffusion = trained.diffusion;
  c.audio = trained.audio;
  if (!user.audio.wavlm_dir.empty()) c.audio.wavlm_dir = user.audio.wavlm_dir;
  if (!user.audio.cache_dir.empty()) c.audio.cache_dir = user.audio.cache_dir;
  return c;
}

DyadGenerator::DyadGenerator(TrainedModel trained, const Config& config)
    : model_(std::move(trained.model)),
      diffusion_(config.diffusion),
      meta_(std::move(trained.meta)),
      config_(config),
      skeleton_(store_skeleton(meta_.store)) {
  forward_ = skeleton_forward(skeleton_, find_mirror_pairs(skeleton_, config.data.mirror_pairs));
  mean_ = torch::tensor(meta_.motion_mean);
  std_ = torch::tensor(meta_.motion_std);
  auto rest = rest_positions(skeleton_);
  double low = rest[0].y(), high = rest[0].y();
  for (const auto& p : rest) low = std::min(low, p.y()), high = std::max(high, p.y());
  head_height_ = high - low;
  filter_ =
      filter_columns(skeleton_, meta_.motion_std, meta_.motion_dim, config.infer.post.still_joints,
                     meta_.store.fps, config.infer.post.output_smooth_head);
  model_->eval();
}

RoundGeometry DyadGenerator::round_geometry(int round, const RoundSpan& span,
                                            const Placement initial[2], const GeneratedDyad& out,
                                            int head_joint) const {
  RoundGeometry g;
  g.round = round;
  const int start = span.start;
  g.start = start;
  g.frames = meta_.store.clip_frames;
  g.first_new = span.first_new;
  g.fps = meta_.store.fps;
  const int last = start + g.first_new - 1;  // the last known frame
  for (int p = 0; p < 2; ++p) {
    if (round == 0) {
      g.place[p] = initial[p];
      g.head_world[p] = initial[p].to_world(Eigen::Vector3d(0, head_height_, 0));
      g.root_canonical[p] = Eigen::Vector2d::Zero();
      g.heading_canonical[p] = 0;
      continue;
    }
    const Motion& world = out.motion[p];
    const int s = local(out, start), l = local(out, last);
    Placement& place = g.place[p];
    place.yaw = heading(world, s, forward_);
    place.shift = Eigen::Vector3d(world.root_positions[s].x(), 0, world.root_positions[s].z());
    g.head_world[p] = world_positions(slice_motion(world, l, 1))[head_joint];
    const Eigen::Vector3d root = place.to_canonical(world.root_positions[l]);
    g.root_canonical[p] = Eigen::Vector2d(root.x(), root.z());
    g.heading_canonical[p] = heading(world, l, forward_) - place.yaw;
  }
  return g;
}

RoundView DyadGenerator::director_view(const RoundGeometry& g, int64_t frames,
                                       const Placement initial[2], const GeneratedDyad& out,
                                       int head_joint) const {
  RoundView view;
  view.round = g.round;
  view.start_s = (g.start + g.first_new) / g.fps;
  view.end_s = std::min<int64_t>(g.start + g.frames, frames) / g.fps;
  view.last_frame = g.round == 0 ? -1 : g.start + g.first_new - 1;
  for (int p = 0; p < 2; ++p) {
    PersonView& pv = view.person[p];
    pv.head_height = head_height_;
    if (g.round == 0) {
      pv.body = TopView{initial[p].shift.x(), -initial[p].shift.z(), initial[p].yaw};
      pv.head_alpha = pv.body.alpha;
    } else {
      const Motion& world = out.motion[p];
      const int f = local(out, view.last_frame);
      pv.body = TopView{world.root_positions[f].x(), -world.root_positions[f].z(),
                        heading(world, f, forward_)};
      Motion last = slice_motion(world, f, 1);
      Eigen::Vector3d d = world_rotations(last)[head_joint] * forward_;
      pv.head_alpha = std::atan2(-d.z(), d.x());
      pv.head_height = world_positions(last)[head_joint].y();
      view.motion[p] = &out.motion[p];
      view.motion_first = out.first_frame;
    }
  }
  return view;
}

at::Tensor DyadGenerator::known_prefix(const RoundGeometry& g, const GeneratedDyad& out) const {
  const int L = g.first_new, D = meta_.motion_dim;
  std::vector<at::Tensor> prefix;
  for (int p = 0; p < 2; ++p) {
    const Motion& world = out.motion[p];
    const Placement& place = g.place[p];
    const int s = local(out, g.start);
    Motion known = slice_motion(world, s, L);
    transform_motion(known, 0, -place.shift);
    transform_motion(known, -place.yaw, Eigen::Vector3d::Zero());
    // The root the frame before the window had; none where the window starts the conversation
    // (a live round before the first K frames: its first velocity is zero, as the first frame's).
    std::optional<Eigen::Vector3d> prev;
    if (s > 0) {
      prev = place.to_canonical(world.root_positions[s - 1]);
      prev->y() = world.root_positions[s - 1].y();
    }
    FeatureMatrix f = motion_to_features(known, prev);
    auto t = torch::from_blob(f.data(), {L, D}, torch::kFloat32).clone();
    // As it is: the sampler clamps what the network sees of it, the join continues it.
    prefix.push_back((t - mean_) / std_);
  }
  return torch::stack(prefix);
}

at::Tensor DyadGenerator::partner_places(const RoundGeometry& g, const Placement initial[2],
                                         const GeneratedDyad& out, bool has_layout) const {
  std::vector<float> pp;
  for (int p = 0; p < 2; ++p) {
    if (!has_layout) {
      pp.insert(pp.end(), 3, std::nanf(""));
      continue;
    }
    const Eigen::Vector3d other =
        g.round == 0 ? initial[1 - p].shift : out.motion[1 - p].root_positions[local(out, g.start)];
    const Eigen::Vector3d c = g.place[p].to_canonical(other);
    const auto f = partner_position_features(c.x(), c.z());
    pp.insert(pp.end(), f.begin(), f.end());
  }
  return torch::tensor(pp).view({2, 3});
}

void DyadGenerator::append_new_frames(const at::Tensor& x0, const RoundGeometry& g, int64_t frames,
                                      int64_t first_frame, Motion (&motion)[2]) const {
  const InferConfig& ic = config_.infer;
  const int K = g.frames, J = skeleton_.size(), D = meta_.motion_dim;
  auto feats = (x0 * std_ + mean_).contiguous();
  for (int p = 0; p < 2; ++p) {
    FeatureMatrix f(K, D);
    std::memcpy(f.data(), feats[p].data_ptr<float>(), sizeof(float) * K * D);
    decode_root(f, J, ic.root.mode, ic.root.blend, g.first_new, ic.post.join_frames);
    Motion m = features_to_motion(f, skeleton_, g.fps);
    transform_motion(m, g.place[p].yaw, g.place[p].shift);
    Motion& world = motion[p];
    const int keep_until = static_cast<int>(std::min<int64_t>(K, frames - g.start));
    if (first_frame + world.frames != g.start + g.first_new)
      throw std::logic_error(
          fmt::format("round {}: its new frames start at {}, the motion so "
                      "far ends at {}",
                      g.round, g.start + g.first_new, first_frame + world.frames));
    for (int k = g.first_new; k < keep_until; ++k) {
      for (int j = 0; j < J; ++j) world.rotations.push_back(m.rot(k, j));
      world.root_positions.push_back(m.root_positions[k]);
      for (int t = 0; t < m.translated_count(); ++t)
        world.translations.push_back(m.translation(k, t));
      ++world.frames;
    }
  }
}

DyadRun DyadGenerator::begin(const SignalSet& given, uint64_t seed,
                             const FeatureMatrix& audio_a) const {
  const InferConfig& ic = config_.infer;
  const int J = skeleton_.size(), D = meta_.motion_dim;
  DyadRun run;
  run.signals = given;  // the director's signals join round by round
  run.silence = quietest_frame(audio_a);
  run.guidance.emplace(make_guidance());
  run.gen = at::detail::createCPUGenerator(seed);
  run.energy_rng.seed(seed ^ 0x656e65726779ull);  // "energy"
  Layout layout{ic.placement.theta_deg, ic.placement.phi_deg, ic.placement.distance};
  if (run.signals.has_layout) layout = run.signals.layout;
  const TopView a{0, 0, 0};
  const TopView b = place_partner(a, layout.theta_deg * M_PI / 180, layout.phi_deg * M_PI / 180,
                                  layout.distance_m);
  run.initial[0] = placement_of(a);
  run.initial[1] = placement_of(b);
  run.out.rounds = nlohmann::json::array();
  for (int p = 0; p < 2; ++p) {
    for (Motion* m : {&run.out.motion[p], &run.out.raw[p]}) {
      m->skeleton = skeleton_;
      m->fps = meta_.store.fps;
    }
  }
  return run;
}

bool DyadGenerator::run_round(DyadRun& run, const RoundSpan& span, const FeatureMatrix& audio_a,
                              const FeatureMatrix& audio_b, const RoundDirector& director,
                              const StateTracks& tracks) {
  const InferConfig& ic = config_.infer;
  const int K = meta_.store.clip_frames;
  const FeatureMatrix* audio[2] = {&audio_a, &audio_b};
  Guidance& guidance = *run.guidance;
  GeneratedDyad& out = run.out;
  const RoundGeometry g = round_geometry(run.round, span, run.initial, out, guidance.head_joint());
  nlohmann::json agent_record;
  if (director) {
    const RoundView view =
        director_view(g, span.keep_until, run.initial, out, guidance.head_joint());
    for (const Signal& s : director(view, agent_record)) run.signals.signals.push_back(s);
  }
  RoundDirection d = signals_to_constraints(run.signals, g, ic.guidance, ic.placement.state);

  RoundInput in;
  std::vector<at::Tensor> as, ap, st;
  for (int p = 0; p < 2; ++p) {
    as.push_back(window(*audio[p], g.start - span.audio_first, K, run.silence));
    ap.push_back(window(*audio[1 - p], g.start - span.audio_first, K, run.silence));
    const bool moved = d.state[p] == 1 && d.constraints[p].root;
    st.push_back(state_track(d.state[p], tracks.person[p], moved, g));
    d.constraints[p].seated = d.state[p] == 2;
  }
  in.constraints = d.constraints;
  in.audio_self = torch::stack(as);
  in.audio_partner = torch::stack(ap);
  in.state = torch::stack(st);
  if (g.first_new > 0) in.prefix = known_prefix(g, out);
  if (model_->options().model.partner_condition)
    in.partner = partner_places(g, run.initial, out, run.signals.has_layout);
  nlohmann::json energy_record;
  if (model_->condition()->has_energy())
    in.energy = round_energy(*model_->condition(), ic.energy, run, g, tracks, energy_record);

  const bool guided = in.constraints[0].any() || in.constraints[1].any();
  SamplerTiming timing;
  DdimOptions steps = ic.ddim;
  if (run.ddim_steps > 0) steps.steps = run.ddim_steps;
  at::Tensor x0 = sample_round(model_, diffusion_.schedule, diffusion_.prediction,
                               guided ? &guidance : nullptr, steps, in, run.gen, &timing);
  // A network that diverged says so here, not as a BVH another tool cannot read.
  if (!torch::isfinite(x0).all().item<bool>())
    throw std::runtime_error(fmt::format(
        "generate: round {} (frames {}-{}) sampled a non-finite motion ({} DDIM steps{})", g.round,
        g.start + g.first_new, g.start + g.frames, steps.steps, guided ? ", guided" : ""));
  // The network's own frames, decoded alone (raw/: evaluate's `raw` row).
  if (run.keep_raw) append_new_frames(x0, g, span.keep_until, out.first_frame, out.raw);
  nlohmann::json post = filter_window(x0, g.first_new, ic.post, filter_);
  post.push_back(
      {{"step", "root_decode"}, {"mode", mode_name(ic.root.mode)}, {"blend", ic.root.blend}});
  append_new_frames(x0, g, span.keep_until, out.first_frame, out.motion);

  out.network_s += timing.network_s;
  out.other_s += timing.other_s;
  out.rounds.push_back(round_record(g, span.keep_until, d, std::move(agent_record), timing));
  out.rounds.back()["postprocess"] = std::move(post);
  if (!energy_record.is_null()) out.rounds.back()["energy"] = std::move(energy_record);
  ++run.round;
  return guided;
}

GeneratedDyad DyadGenerator::generate(const FeatureMatrix& audio_a, const FeatureMatrix& audio_b,
                                      const SignalSet& given, uint64_t seed,
                                      const RoundDirector& director, const StateTracks& tracks) {
  const int K = meta_.store.clip_frames, hop = config_.infer.ddim.hop;
  const int64_t N = std::max(audio_a.rows(), audio_b.rows());
  const int rounds = N <= K ? 1 : 1 + static_cast<int>((N - K + hop - 1) / hop);
  DyadRun run = begin(given, seed, audio_a);
  run.keep_raw = true;
  Progress progress("generate", rounds, "rounds");
  for (int r = 0; r < rounds; ++r) {
    const RoundSpan span{r * hop, r == 0 ? 0 : K - hop, N};
    const bool guided = run_round(run, span, audio_a, audio_b, director, tracks);
    progress.advance(
        1,
        fmt::format(
            "frames {}-{}{}", span.start + span.first_new, std::min<int64_t>(span.start + K, N),
            guided ? fmt::format(", {} constraint(s)", run.out.rounds.back()["constraints"].size())
                   : ""));
  }
  run.out.signals = run.signals;
  const InferConfig& ic = config_.infer;
  run.out.postprocess = postprocess_steps(ic);
  const JointSets js = joint_sets(skeleton_, config_.data.mirror_pairs);
  if (ic.post.foot_lock) lock_feet(run.out, {js.foot[0], js.foot[1]});
  nlohmann::json& ground = postprocess_step(run.out.postprocess, "ground");
  if (ic.post.ground) {
    // Feet on the floor (data/motion/ground.h): each person's root lifted where a foot point sinks.
    const int ease = static_cast<int>(std::lround(ic.post.ground_ease_s * meta_.store.fps));
    for (int p = 0; p < 2; ++p) {
      Motion& m = run.out.motion[p];
      const GroundReport g = keep_feet_above_floor(m, {js.foot[0], js.foot[1]}, 0.0, ease);
      ground[p ? "b" : "a"] = {
          {"frames_lifted", g.frames_lifted}, {"frames", m.frames}, {"max_lift_m", g.max_lift}};
      if (g.frames_lifted)
        log::info(
            "generate: person {}: the feet under the floor near {} of {} frames, the root "
            "lifted by up to {:.1f} cm (infer.ground)",
            p ? 'b' : 'a', g.frames_lifted, m.frames, 100 * g.max_lift);
    }
  }
  return std::move(run.out);
}

void DyadGenerator::lock_feet(GeneratedDyad& out, const std::vector<int>& feet) const {
  const PostprocessOptions& post = config_.infer.post;
  nlohmann::json& step = postprocess_step(out.postprocess, "foot_lock");
  for (int p = 0; p < 2; ++p) {
    const FootLockReport r =
        lock_planted_feet(out.motion[p], feet,
                          {post.foot_lock_speed, post.foot_lock_height, post.foot_lock_smooth_s});
    step[p ? "b" : "a"] = {{"frames_planted", r.frames_planted},
                           {"frames", out.motion[p].frames},
                           {"max_shift_m", r.max_shift},
                           {"slide_before_m_s", r.slide_before},
                           {"slide_after_m_s", r.slide_after}};
    log::info(
        "generate: person {}: a foot planted on {} of {} frames, sliding {:.2f} cm/s, now {:.2f}; "
        "the root shifted by up to {:.1f} cm (infer.foot_lock)",
        p ? 'b' : 'a', r.frames_planted, out.motion[p].frames, 100 * r.slide_before,
        100 * r.slide_after, 100 * r.max_shift);
  }
}

Guidance DyadGenerator::make_guidance() const {
  const InferConfig& ic = config_.infer;
  return Guidance(skeleton_, mean_, std_, forward_, ic.guidance, ic.root, ic.post.join_frames,
                  meta_.store.fps);
}

Eigen::Vector3d DyadGenerator::head_axis() const {
  return make_guidance()
      .head_axis()
      .normalized();  // unit in double (the guidance holds it in float)
}

void DyadGenerator::log_head_axis() const {
  const InferConfig& ic = config_.infer;
  const Guidance g = make_guidance();
  const Eigen::Vector3d a = g.head_axis(), f = forward_.normalized();
  // The axis against the rest forward, in the head's frame: raised by, and turned about the
  // vertical by (a head whose mean pose looks down has its axis raised as much).
  const double raised =
      std::asin(std::clamp(a.y(), -1.0, 1.0)) - std::asin(std::clamp(f.y(), -1.0, 1.0));
  const double turned =
      std::remainder(std::atan2(a.x(), a.z()) - std::atan2(f.x(), f.z()), 2 * M_PI);
  log::info(
      "gaze and nods steer {}'s facing: the body's rest forward raised {:.1f}° and turned "
      "{:.1f}° in the head's frame (infer.head_axis {})",
      skeleton_.names[g.head_joint()], raised * 180 / M_PI, turned * 180 / M_PI,
      mode_name(ic.guidance.head_axis));
}

void check_trained_audio(const std::string& checkpoint, int width, const std::string& trained,
                         const AudioFeatureOptions& ao) {
  // A change of the turn-taking columns, say, changes their number; the bank's running on
  // through speech (stop 46: '+turn+end-bank') kept the width of the one before it ('+turn+bank').
  const int dim = audio_feature_dim(ao);
  const std::string settings = audio_feature_settings(ao);
  if (dim != width)
    throw InputError(fmt::format(
        "{}: trained on {} audio features ('{}'), but this build computes {} for its settings "
        "('{}'): train it again with this build",
        checkpoint, width, trained, dim, settings));
  if (!trained.empty() && trained != settings)
    throw InputError(fmt::format(
        "{}: trained on the audio features '{}', but this build computes '{}' for its settings: "
        "train it again with this build",
        checkpoint, trained, settings));
}

DyadGenerator load_generator(const std::string& checkpoint, const Config& overrides) {
  TrainedModel trained = load_trained_model(checkpoint, overrides.infer.ddim.use_ema);
  log::info("sampling with the {} weights of {}", trained.ema ? "EMA" : "trained", checkpoint);
  const Config resolved = generation_config(trained.config, overrides);
  DyadGenerator g(std::move(trained), resolved);
  check_trained_audio(checkpoint, g.meta().audio_dim, g.meta().audio_features,
                      audio_feature_options(g.config().audio, g.meta().store.fps));
  g.log_head_axis();
  return g;
}

}  // namespace sa
