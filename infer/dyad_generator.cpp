#include "infer/dyad_generator.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>

#include "core/errors.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/motion/motion_state.h"
#include "infer/projection.h"
#include "infer/root_decode.h"
#include "infer/sampler.h"
#include "model/condition_encoder.h"
#include "scene/world.h"

namespace sa {
namespace {

// Nod amplitude on the head's pitch at the nod's middle: a 2 Hz oscillation under a raised-
// cosine envelope over the nod (as the synthetic corpus nods, 10 degrees; a half-sine envelope
// starts and ends with a slope, a jerk the data never has).
constexpr double kNodDegrees = 10.0;
constexpr double kNodHz = 2.0;
constexpr double kImitationLeadS = 0.5;  // imitation starts this long before the trigger

// Rows [start, start + K) of `f`, with rows past the end copied from `pad`.
at::Tensor window(const FeatureMatrix& f, int64_t start, int64_t K, const Eigen::RowVectorXf& pad) {
  auto out = torch::empty({K, f.cols()});
  for (int64_t k = 0; k < K; ++k) {
    const float* src = start + k < f.rows() ? f.row(start + k).data() : pad.data();
    std::memcpy(out[k].data_ptr<float>(), src, sizeof(float) * f.cols());
  }
  return out;
}

Eigen::Vector3d rotate_about(const Eigen::Vector3d& v, const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()) * v;
}

}  // namespace

DyadGenerator::DyadGenerator(Denoiser model, const CheckpointMeta& meta, const Config& config)
    : model_(std::move(model)),
      meta_(meta),
      config_(config),
      skeleton_(store_skeleton(meta.store)) {
  forward_ = skeleton_forward(skeleton_, find_mirror_pairs(skeleton_, config.data.mirror_pairs));
  mean_ = torch::tensor(meta.motion_mean);
  std_ = torch::tensor(meta.motion_std);
  auto rest = rest_positions(skeleton_);
  double low = rest[0].y(), high = rest[0].y();
  for (const auto& p : rest) low = std::min(low, p.y()), high = std::max(high, p.y());
  head_height_ = high - low;
  // The upper body's rotation columns (joints above the root at rest): infer.output_smooth_s.
  for (int j = 1; j < skeleton_.size(); ++j)
    if (rest[j].y() > rest[0].y() + 0.05)
      for (int k = 0; k < 3; ++k) upper_rotation_dims_.push_back(3 * j + k);
  model_->eval();
}

GeneratedDyad DyadGenerator::generate(const FeatureMatrix& audio_a, const FeatureMatrix& audio_b,
                                      const SignalSet& given, uint64_t seed,
                                      const RoundDirector& director, const StateTracks& tracks) {
  SignalSet signals = given;  // the director's signals join round by round
  const InferConfig& ic = config_.infer;
  const int K = meta_.store.clip_frames, hop = ic.hop, L = K - hop;
  const double fps = meta_.store.fps;
  const int64_t N = std::max(audio_a.rows(), audio_b.rows());
  const int rounds = N <= K ? 1 : 1 + static_cast<int>((N - K + hop - 1) / hop);
  const FeatureMatrix* audio[2] = {&audio_a, &audio_b};
  // Silence: the quietest frame of the conversation pads past the end.
  Eigen::RowVectorXf silence = Eigen::RowVectorXf::Zero(audio_a.cols());
  if (audio_a.rows() > 0) silence = audio_a.row(0);
  for (int64_t r = 0; r < audio_a.rows(); ++r) {
    if (audio_a.row(r).sum() < silence.sum()) silence = audio_a.row(r);
  }
  NoiseSchedule schedule(config_.diffusion);
  const Prediction prediction = parse_prediction(config_.diffusion.prediction);
  Guidance guidance(skeleton_, mean_, std_, forward_, ic, fps);
  at::Generator gen = at::detail::createCPUGenerator(seed);

  Layout layout{ic.theta_deg, ic.phi_deg, ic.distance};
  if (signals.has_layout) layout = signals.layout;
  TopView a{0, 0, 0};
  TopView b = place_partner(a, layout.theta_deg * M_PI / 180, layout.phi_deg * M_PI / 180,
                            layout.distance_m);
  Placement initial[2] = {placement_of(a), placement_of(b)};

  GeneratedDyad out;
  out.rounds = nlohmann::json::array();
  for (int p = 0; p < 2; ++p) {
    out.motion[p].skeleton = skeleton_;
    out.motion[p].fps = fps;
  }
  const int J = skeleton_.size(), D = meta_.motion_dim;
  Progress progress("generate", rounds, "rounds");
  for (int r = 0; r < rounds; ++r) {
    const int w = r * hop;
    const int first_new = r == 0 ? 0 : L;
    Placement place[2];
    RoundInput in;
    std::vector<at::Tensor> as, ap, st, prefix;
    in.constraints.resize(2);
    Eigen::Vector3d head_world[2];
    for (int p = 0; p < 2; ++p) {
      Motion& world = out.motion[p];
      if (r == 0) {
        place[p] = initial[p];
        head_world[p] = initial[p].to_world(Eigen::Vector3d(0, head_height_, 0));
      } else {
        place[p].yaw = heading(world, w, forward_);
        place[p].shift =
            Eigen::Vector3d(world.root_positions[w].x(), 0, world.root_positions[w].z());
        auto pos = world_positions(slice_motion(world, w + L - 1, 1));
        head_world[p] = pos[guidance.head_joint()];
        Motion known = slice_motion(world, w, L);
        transform_motion(known, 0, -place[p].shift);
        transform_motion(known, -place[p].yaw, Eigen::Vector3d::Zero());
        Eigen::Vector3d prev = place[p].to_canonical(world.root_positions[w - 1]);
        prev.y() = world.root_positions[w - 1].y();
        FeatureMatrix f = motion_to_features(known, prev);
        auto t = torch::from_blob(f.data(), {L, D}, torch::kFloat32).clone();
        // As it is: the sampler clamps what the network sees of it, the join continues it.
        prefix.push_back((t - mean_) / std_);
      }
      as.push_back(window(*audio[p], w, K, silence));
      ap.push_back(window(*audio[1 - p], w, K, silence));
    }
    nlohmann::json agent_record;
    if (director) {
      RoundView view;
      view.round = r;
      view.start_s = (w + first_new) / fps;
      view.end_s = std::min<int64_t>(w + K, N) / fps;
      view.last_frame = r == 0 ? -1 : w + L - 1;
      for (int p = 0; p < 2; ++p) {
        PersonView& pv = view.person[p];
        pv.head_height = head_height_;
        if (r == 0) {
          pv.body = TopView{initial[p].shift.x(), -initial[p].shift.z(), initial[p].yaw};
          pv.head_alpha = pv.body.alpha;
        } else {
          const Motion& world = out.motion[p];
          const int f = w + L - 1;
          pv.body = TopView{world.root_positions[f].x(), -world.root_positions[f].z(),
                            heading(world, f, forward_)};
          Motion last = slice_motion(world, f, 1);
          Eigen::Vector3d d = world_rotations(last)[guidance.head_joint()] * forward_;
          pv.head_alpha = std::atan2(-d.z(), d.x());
          pv.head_height = world_positions(last)[guidance.head_joint()].y();
        }
        view.motion[p] = r == 0 ? nullptr : &out.motion[p];
      }
      for (const Signal& s : director(view, agent_record)) signals.signals.push_back(s);
    }
    // Signals -> constraints in each person's canonical frame.
    nlohmann::json round_signals = nlohmann::json::array(), constraints = nlohmann::json::array();
    auto state_of = [](const std::string& name) {
      return name == "walk" ? 1 : name == "sit" ? 2 : 0;
    };
    std::vector<int> state(2, state_of(ic.state));
    for (int p = 0; p < 2; ++p) {
      if (!signals.posture[p].empty()) state[p] = state_of(signals.posture[p]);
    }
    for (const Signal& s : signals.signals) {
      const int p = s.person;
      RoundConstraints& c = in.constraints[p];
      const int f0 = static_cast<int>(std::lround(s.start_s * fps)) - w;
      const int f1 = f0 + static_cast<int>(std::lround(s.duration_s * fps));
      const bool starts_here =
          f0 >= first_new && f0 < K;  // the new frames of rounds do not overlap
      const bool overlaps = f1 > first_new && f0 < K;
      // Gaze and nod targets ease in after their start and out after their end.
      const int ease = static_cast<int>(std::lround(ic.guidance_ease_s * fps));
      const bool eased_overlap = f1 + ease > first_new && f0 < K;
      if (s.type == SignalType::kMove && starts_here) {
        // Displacement in the person's frame at the round's first new frame, reached at its end.
        Eigen::Vector3d base = r == 0
                                   ? Eigen::Vector3d::Zero()
                                   : place[p].to_canonical(out.motion[p].root_positions[w + L - 1]);
        double h = r == 0 ? 0.0 : heading(out.motion[p], w + L - 1, forward_) - place[p].yaw;
        Eigen::Vector2d fwd(std::cos(h), -std::sin(h)), left(-std::sin(h), -std::cos(h));
        c.root = true;
        c.root_frame = K - 1;
        c.root_from = first_new;
        c.root_start = Eigen::Vector2d(base.x(), base.z());
        c.root_start_yaw = h;
        c.root_xz = Eigen::Vector2d(base.x(), base.z()) + s.forward_m * fwd + s.left_m * left;
        c.root_yaw = h + s.turn_deg * M_PI / 180;
        state[p] = 1;  // walk for the round (paper "Interaction Guided Motion Generation")
        round_signals.push_back(
            {{"type", "move"}, {"person", p ? "b" : "a"}, {"start_s", s.start_s}});
        const Eigen::Vector3d world =
            place[p].to_world(Eigen::Vector3d(c.root_xz.x(), 0, c.root_xz.y()));
        constraints.push_back({{"person", p ? "b" : "a"},
                               {"root_frame", c.root_frame},
                               {"root_xz", {c.root_xz.x(), c.root_xz.y()}},
                               {"root_yaw_deg", c.root_yaw * 180 / M_PI},
                               {"world_frame", w + c.root_frame},
                               {"world_xz", {world.x(), world.z()}},
                               {"world_yaw_deg", (c.root_yaw + place[p].yaw) * 180 / M_PI}});
      } else if ((s.type == SignalType::kGaze || s.type == SignalType::kNod) && eased_overlap) {
        Eigen::Vector3d own = place[p].to_canonical(head_world[p]);
        Eigen::Vector3d to_partner = (place[p].to_canonical(head_world[1 - p]) - own).normalized();
        Eigen::Vector3d base = s.type == SignalType::kGaze ? to_partner : Eigen::Vector3d(1, 0, 0);
        if (s.type == SignalType::kNod) {
          for (const Signal& g : signals.signals) {  // nod around the gaze direction when both hold
            if (g.type == SignalType::kGaze && g.person == p && g.start_s <= s.start_s &&
                g.start_s + g.duration_s >= s.start_s)
              base = to_partner;
          }
        }
        Eigen::Vector3d lateral = base.cross(Eigen::Vector3d::UnitY());
        int from = std::max(f0, first_new), to = std::min(f1 + ease, K);
        if (s.type == SignalType::kGaze) {
          // Partner canonical -> own canonical: R(yaw_q - yaw_p), R(-yaw_p) (s_q - s_p).
          c.partner_yaw = place[1 - p].yaw - place[p].yaw;
          c.partner_shift = place[p].direction_to_canonical(place[1 - p].shift - place[p].shift);
          // Several gaze signals in one window: their union.
          const bool first = c.gaze_frames.empty();
          c.gaze_from = first ? f0 : std::min(c.gaze_from, f0);
          c.gaze_to = first ? f1 : std::max(c.gaze_to, f1);
          c.gaze_ease = ease;
          for (int f = from; f < to; ++f) {
            c.gaze_frames.push_back(f);
            c.gaze_weights.push_back(constraint_weight(f, f0, f1, ease));
          }
        }
        for (int f = from; f < to && s.type == SignalType::kNod; ++f) {
          const double half = f < f1 ? std::sin(M_PI * (f - f0 + 0.5) / (f1 - f0)) : 0.0,
                       envelope = half * half;
          const double angle =
              kNodDegrees * M_PI / 180 * envelope * std::sin(2 * M_PI * kNodHz * (f - f0) / fps);
          c.head_frames.push_back(f);
          c.head_targets.push_back(rotate_about(base, lateral, angle));
          c.head_weights.push_back(constraint_weight(f, f0, f1, ease));
        }
        round_signals.push_back({{"type", signal_type_name(s.type)},
                                 {"person", p ? "b" : "a"},
                                 {"start_s", s.start_s},
                                 {"duration_s", s.duration_s}});
        constraints.push_back({{"person", p ? "b" : "a"},
                               {"head_frames", {from, std::min(f1, K)}},
                               {"eased_to", to},
                               {"kind", signal_type_name(s.type)},
                               {"target_first", {base.x(), base.y(), base.z()}}});
      } else if (s.type == SignalType::kImitate && overlaps) {
        c.imitate_from = std::max(first_new, f0 - static_cast<int>(kImitationLeadS * fps));
        c.imitate_to = std::min(K, std::max(f1, f0 + 1));
        round_signals.push_back({{"type", "imitate"},
                                 {"person", p ? "b" : "a"},
                                 {"start_s", s.start_s},
                                 {"duration_s", s.duration_s}});
        constraints.push_back({{"person", p ? "b" : "a"},
                               {"imitate_frames", {c.imitate_from, c.imitate_to}},
                               {"cutoff_t", ic.imitation_cutoff}});
      }
    }
    for (int p = 0; p < 2; ++p) {
      auto s = torch::full({K}, state[p], torch::kLong);
      const std::vector<int>& track = tracks.person[p];
      const bool moved = state[p] == 1 && in.constraints[p].root;
      if (!track.empty() && !moved) {
        auto* d = s.data_ptr<int64_t>();
        for (int k = 0; k < K; ++k) d[k] = track[std::min<size_t>(w + k, track.size() - 1)];
        state[p] = d[std::min(K - 1, first_new)];
      }
      in.constraints[p].seated = state[p] == 2;
      st.push_back(s);
    }
    in.smooth_dims = upper_rotation_dims_;
    in.position_only_join = {3 * J + 1, 3 * J + 4};
    for (int64_t col = 3 * J + 6; col < D; ++col) in.position_only_join.push_back(col);
    in.fps = fps;
    in.audio_self = torch::stack(as);
    in.audio_partner = torch::stack(ap);
    in.state = torch::stack(st);
    if (!prefix.empty()) in.prefix = torch::stack(prefix);
    // Where each one's partner stands at the window's first frame, in the person's own frame:
    // known when the director placed them (a layout), else unknown to the model.
    if (model_->options().model.partner_condition) {
      std::vector<float> pp;
      for (int p = 0; p < 2; ++p) {
        if (!signals.has_layout) {
          pp.insert(pp.end(), 3, std::nanf(""));
          continue;
        }
        const Eigen::Vector3d other =
            r == 0 ? initial[1 - p].shift : out.motion[1 - p].root_positions[w];
        const Eigen::Vector3d c = place[p].to_canonical(other);
        const auto f = partner_position_features(c.x(), c.z());
        pp.insert(pp.end(), f.begin(), f.end());
      }
      in.partner = torch::tensor(pp).view({2, 3});
    }
    bool guided = in.constraints[0].any() || in.constraints[1].any();
    SamplerTiming timing;
    auto x0 = sample_round(model_, schedule, prediction, guided ? &guidance : nullptr, ic, in, gen,
                           &timing);
    auto feats = (x0 * std_ + mean_).contiguous();
    for (int p = 0; p < 2; ++p) {
      FeatureMatrix f(K, D);
      std::memcpy(f.data(), feats[p].data_ptr<float>(), sizeof(float) * K * D);
      decode_root(f, J, ic.root_decode, ic.root_blend, r == 0 ? 0 : L, ic.join_frames);
      Motion m = features_to_motion(f, skeleton_, fps);
      transform_motion(m, place[p].yaw, place[p].shift);
      Motion& world = out.motion[p];
      const int keep_until = std::min<int64_t>(K, N - w);
      for (int k = first_new; k < keep_until; ++k) {
        for (int j = 0; j < J; ++j) world.rotations.push_back(m.rot(k, j));
        world.root_positions.push_back(m.root_positions[k]);
        for (int t = 0; t < m.translated_count(); ++t)
          world.translations.push_back(m.translation(k, t));
        ++world.frames;
      }
    }
    out.network_s += timing.network_s;
    out.other_s += timing.other_s;
    out.rounds.push_back({{"round", r},
                          {"start_s", w / fps},
                          {"window", {w, w + K}},
                          {"new_frames", {w + first_new, std::min<int64_t>(w + K, N)}},
                          {"state",
                           {motion_state_name(static_cast<MotionState>(state[0])),
                            motion_state_name(static_cast<MotionState>(state[1]))}},
                          {"signals", round_signals},
                          {"constraints", constraints},
                          {"agent", agent_record},
                          {"network_s", timing.network_s},
                          {"other_s", timing.other_s}});
    progress.advance(
        1, fmt::format("frames {}-{}{}", w + first_new, std::min<int64_t>(w + K, N),
                       guided ? fmt::format(", {} constraint(s)", constraints.size()) : ""));
  }
  out.signals = signals;
  return out;
}

DyadGenerator load_generator(const std::string& checkpoint, const Config& overrides) {
  CheckpointMeta meta = read_checkpoint_meta(checkpoint);
  Config trained = parse_config_text(meta.config_yaml, checkpoint + " (config)");
  Denoiser model(DenoiserOptions{meta.motion_dim, meta.audio_dim, trained.model});
  const bool ema = load_sampling_weights(checkpoint, model, overrides.infer.use_ema);
  log::info("sampling with the {} weights of {}", ema ? "EMA" : "trained", checkpoint);
  Config c = overrides;
  c.model = trained.model;
  c.diffusion = trained.diffusion;
  return DyadGenerator(model, meta, c);
}

}  // namespace sa
