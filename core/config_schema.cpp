// The schema of the config files: every key, its type and its allowed values.
#include "core/config.h"

#include <fmt/format.h>

#include <string>

#include "core/errors.h"

namespace sa {
namespace {

// infer.*'s modes and their names in the YAML.
const std::vector<std::pair<std::string, RootDecode>> kRootDecodeNames = {
    {"position", RootDecode::kPosition},
    {"velocity", RootDecode::kVelocity},
    {"blend", RootDecode::kBlend},
    {"drift", RootDecode::kDrift}};
const std::vector<std::pair<std::string, GuidanceMode>> kGuidanceNames = {
    {"project", GuidanceMode::kProject}, {"gradient", GuidanceMode::kGradient}};
const std::vector<std::pair<std::string, GuidanceCarry>> kCarryNames = {
    {"all", GuidanceCarry::kAll}, {"guided", GuidanceCarry::kGuided}, {"off", GuidanceCarry::kOff}};
const std::vector<std::pair<std::string, HeadAxisMode>> kHeadAxisNames = {
    {"data", HeadAxisMode::kData}, {"rest", HeadAxisMode::kRest}};
const std::vector<std::pair<std::string, StillJoints>> kStillJointsNames = {
    {"legs", StillJoints::kLegs}, {"all", StillJoints::kAll}};
const std::vector<std::pair<std::string, EnergyMode>> kEnergyNames = {{"draw", EnergyMode::kDraw},
                                                                      {"fixed", EnergyMode::kFixed},
                                                                      {"off", EnergyMode::kOff},
                                                                      {"data", EnergyMode::kData}};

template <typename E>
const char* name_in(const std::vector<std::pair<std::string, E>>& names, E value) {
  for (const auto& [name, e] : names)
    if (e == value) return name.c_str();
  return "?";
}

void visit(FieldVisitor& v, RunConfig& c) {
  v.field("name", c.name);
  v.field("dir", c.dir);
}

void visit(FieldVisitor& v, RuntimeConfig& c) {
  v.field("threads", c.threads, at_least(0));
  v.field("device", c.device, {"auto", "cpu", "cuda"});
  v.field("seed", c.seed, at_least(0));
  v.field("log_level", c.log_level, {"debug", "info", "warn", "error"});
}

void visit(FieldVisitor& v, DataConfig& c) {
  v.field("manifest", c.manifest);
  v.field("store", c.store);
  v.field("fps", c.fps, between(1, 1000));
  v.field("clip_frames", c.clip_frames, between(2, 100000));
  v.field("stride_frames", c.stride_frames, between(1, 100000));
  v.field("mirror", c.mirror);
  v.field("val_fraction", c.val_fraction, between(0, 0.5));
  v.field("test_fraction", c.test_fraction, between(0, 0.5));
  v.field("mirror_pairs", c.mirror_pairs);
  v.field("root_joint", c.root_joint);
  v.field("walk_speed", c.walk_speed, positive());
  v.field("sit_height", c.sit_height, {0.0, 1.0, true, true});
  v.field("max_length_mismatch_s", c.max_length_mismatch_s, at_least(0));
}

void visit(FieldVisitor& v, AudioConfig& c) {
  v.field("features", c.features, {"mel", "wavlm"});
  v.field("wavlm_dir", c.wavlm_dir);
  v.field("wavlm_layer", c.wavlm_layer, between(-1, 100));
  v.field("cache_dir", c.cache_dir);
  v.field("sample_rate", c.sample_rate, between(8000, 48000));
  v.field("turn_features", c.turn_features);
  v.field("turn_bank", c.turn_bank);
}

void visit(FieldVisitor& v, ModelConfig& c) {
  v.field("hidden", c.hidden, between(8, 65536));
  v.field("blocks", c.blocks, between(1, 256));
  v.field("heads", c.heads, between(1, 256));
  v.field("ff_mult", c.ff_mult, between(1, 64));
  v.field("cnn_kernel", c.cnn_kernel, between(1, 31));
  v.field("output_kernel", c.output_kernel, between(1, 31));
  v.field("partner_condition", c.partner_condition);
  v.field("audio_norm", c.audio_norm);
  v.field("energy_condition", c.energy_condition);
  v.field("self_condition", c.self_condition);
  v.field("prefix_condition", c.prefix_condition);
  v.field("partner_motion", c.partner_motion);
  v.field("x_skip", c.x_skip);
  v.field("dropout", c.dropout, {0.0, 1.0, false, true});
  v.field("max_frames", c.max_frames, between(1, 100000));
}

void visit(FieldVisitor& v, DiffusionConfig& c) {
  v.field("steps", c.steps, between(2, 100000));
  v.field("schedule", c.schedule, {"linear", "cosine"});
  v.field("beta_start", c.beta_start, {0.0, 1.0, true, true});
  v.field("beta_end", c.beta_end, {0.0, 1.0, true, true});
  v.field("prediction", c.prediction, {"eps", "x0", "v"});
}

void visit(FieldVisitor& v, TrainConfig& c) {
  v.field("batch_size", c.batch_size, between(1, 1 << 20));
  v.field("steps", c.steps, at_least(0));
  v.field("epochs", c.epochs, at_least(0));
  v.field("lr", c.lr, positive());
  v.field("weight_decay", c.weight_decay, at_least(0));
  v.field("grad_clip", c.grad_clip, at_least(0));
  v.field("cond_dropout", c.cond_dropout, between(0, 1));
  v.field("cond_dropout_both", c.cond_dropout_both, between(0, 1));
  v.field("partner_dropout", c.partner_dropout, between(0, 1));
  v.field("energy_dropout", c.energy_dropout, between(0, 1));
  v.field("self_condition_rate", c.self_condition_rate, between(0, 1));
  v.field("prefix_rate", c.prefix_rate, between(0, 1));
  v.field("partner_motion_dropout", c.partner_motion_dropout, between(0, 1));
  v.field("low_t_share", c.low_t_share, between(0, 1));
  v.field("low_t_max", c.low_t_max, between(1, 100000));
  v.field("ema", c.ema, {0.0, 1.0, false, true});
  v.field("warmup_steps", c.warmup_steps, at_least(0));
  v.field("lr_schedule", c.lr_schedule, {"constant", "cosine"});
  v.field("loss_velocity", c.loss_velocity, at_least(0));
  v.field("loss_acceleration", c.loss_acceleration, at_least(0));
  v.field("loss_fk", c.loss_fk, at_least(0));
  v.field("loss_fk_velocity", c.loss_fk_velocity, at_least(0));
  v.field("loss_fk_acceleration", c.loss_fk_acceleration, at_least(0));
  v.field("loss_acceleration_max_t", c.loss_acceleration_max_t, at_least(0));
  v.field("loss_foot", c.loss_foot, at_least(0));
  v.field("loss_floor", c.loss_floor, at_least(0));
  v.field("loss_root_consistency", c.loss_root_consistency, at_least(0));
  v.field("loss_head", c.loss_head, at_least(0));
  v.field("loss_head_velocity", c.loss_head_velocity, at_least(0));
  v.field("min_snr_gamma", c.min_snr_gamma, at_least(0));
  v.field("normalisation", c.normalisation, {"dim", "group", "floor"});
  v.field("std_floor", c.std_floor, between(0, 1));
  v.field("checkpoint_every", c.checkpoint_every, at_least(1));
  v.field("log_every", c.log_every, at_least(1));
  v.field("val_every", c.val_every, at_least(0));
  v.field("val_batches", c.val_batches, at_least(1));
  v.field("amp", c.amp);
  v.field("cache_mb", c.cache_mb, at_least(0));
  v.field("tensorboard", c.tensorboard);
}

// infer.*: flat keys, each filling its stage's struct (in the order the resolved config has always
// listed them, so a run's config.yaml and its hash stay as they were).
void visit(FieldVisitor& v, InferConfig& c) {
  DdimOptions& d = c.ddim;
  GuidanceOptions& g = c.guidance;
  PostprocessOptions& post = c.post;
  PlacementOptions& place = c.placement;
  v.field("checkpoint", c.checkpoint);
  v.field("ddim_steps", d.steps, between(1, 100000));
  v.field("eta", d.eta, between(0, 1));
  v.field("clamp_x0", d.clamp_x0, at_least(0));
  v.field("use_ema", d.use_ema);
  enum_field(v, "root_decode", c.root.mode, kRootDecodeNames);
  v.field("root_blend", c.root.blend, positive());
  v.field("cfg_scale", d.cfg_scale, between(0, 100));
  v.field("cfg_min_t", d.cfg_min_t, at_least(0));
  v.field("hop", d.hop, between(1, 100000));
  v.field("seam_frames", d.seam_frames, between(0, 100000));
  v.field("seam_min_t", d.seam_min_t, at_least(0));
  v.field("join_frames", post.join_frames, between(0, 100000));
  v.field("tau", g.tau, between(0, 1));
  enum_field(v, "guidance", g.mode, kGuidanceNames);
  enum_field(v, "guidance_carry", g.carry, kCarryNames);
  v.field("guidance_smooth_s", g.smooth_s, between(0, 10));
  v.field("guidance_ease_s", g.ease_s, between(0, 10));
  v.field("gaze_tolerance_deg", g.gaze_tolerance_deg, between(0, 90));
  v.field("nod_deg", g.nod_deg, between(0, 45));
  v.field("nod_hz", g.nod_hz, between(0.25, 10));
  v.field("head_turn_max_deg", g.head_turn_max_deg, between(0, 360));
  v.field("head_turn_share", g.head_turn_share, between(0, 1));
  v.field("neck_turn_share", g.neck_turn_share, between(0, 1));
  enum_field(v, "head_axis", g.head_axis, kHeadAxisNames);
  v.field("guidance_updates", g.updates, between(0, 100));
  v.field("output_smooth_s", post.output_smooth_s, between(0, 10));
  v.field("output_smooth_head", post.output_smooth_head);
  v.field("ground", post.ground);
  v.field("ground_ease_s", post.ground_ease_s, between(0, 2));
  v.field("still_smooth_s", post.still_smooth_s, between(0, 10));
  v.field("still_speed_deg_s", post.still_speed_deg_s, between(0, 1e4));
  enum_field(v, "still_joints", post.still_joints, kStillJointsNames);
  v.field("alpha_root_position", g.alpha_root_position, at_least(0));
  v.field("alpha_root_rotation", g.alpha_root_rotation, at_least(0));
  v.field("alpha_head", g.alpha_head, at_least(0));
  v.field("imitation_cutoff", g.imitation_cutoff, at_least(0));
  v.field("state", place.state, {"stand", "walk", "sit"});
  v.field("data_states", place.data_states);
  v.field("data_layout", place.data_layout);
  v.field("distance", place.distance, positive());
  v.field("theta_deg", place.theta_deg, between(-360, 360));
  v.field("phi_deg", place.phi_deg, between(-360, 360));
  v.field("video", c.video);
  enum_field(v, "energy", c.energy.mode, kEnergyNames);
  v.field("energy_quantile", c.energy.quantile, between(0, 1));
  v.field("energy_hold", c.energy.hold, {0.0, 1.0, false, true});
  v.field("foot_lock", post.foot_lock);
  v.field("foot_lock_speed", post.foot_lock_speed, positive());
  v.field("foot_lock_height", post.foot_lock_height, positive());
  v.field("foot_lock_smooth_s", post.foot_lock_smooth_s, between(0, 10));
}

void visit(FieldVisitor& v, AgentConfig& c) {
  v.field("backend", c.backend, {"auto", "openai", "rules", "mock"});
  v.field("base_url", c.base_url);
  v.field("model", c.model);
  v.field("api_key_env", c.api_key_env);
  v.field("cache_dir", c.cache_dir);
  v.field("cache", c.cache);
  v.field("prompt_variant", c.prompt_variant, {"baseline", "stepwise", "full"});
  v.field("module_variants", c.module_variants);
  v.field("prompts_dir", c.prompts_dir);
  v.field("temperature", c.temperature, between(0, 2));
  v.field("timeout_s", c.timeout_s, positive());
  v.field("connect_timeout_s", c.connect_timeout_s, positive());
  v.field("max_tokens", c.max_tokens, between(16, 1000000));
  v.field("round_budget_s", c.round_budget_s, positive());
  v.field("max_retries", c.max_retries, between(0, 100));
  v.field("retry_base_s", c.retry_base_s, at_least(0));
  v.field("retry_max_s", c.retry_max_s, at_least(0));
  v.field("mock_file", c.mock_file);
  v.field("enabled", c.enabled);
  v.field("scene_designer", c.scene_designer);
  v.field("dynamic_controller", c.dynamic_controller);
  v.field("spatial_predictor", c.spatial_predictor);
  v.field("gesture_predictor", c.gesture_predictor);
  v.field("gaze_predictor", c.gaze_predictor);
  v.field("nod_cue", c.nod_cue, {"pause", "words", "both"});
  v.field("decision_integrator", c.decision_integrator);
  v.field("visual_descriptor", c.visual_descriptor);
  v.field("vision_model", c.vision_model);
  v.field("asr_base_url", c.asr_base_url);
  v.field("asr_model", c.asr_model);
}

void visit(FieldVisitor& v, EvalConfig& c) {
  v.field("fgd_extractor", c.fgd_extractor);
  v.field("fgd_window", c.fgd_window, between(8, 100000));
  v.field("fgd_hop", c.fgd_hop, between(1, 100000));
  v.field("fgd_latent", c.fgd_latent, between(2, 4096));
  v.field("fgd_steps", c.fgd_steps, at_least(0));
  v.field("fgd_batch", c.fgd_batch, between(1, 1 << 20));
  v.field("fgd_lr", c.fgd_lr, positive());
  v.field("split", c.split, {"test", "val"});
  v.field("clip_frames", c.clip_frames, between(2, 1000000));
  v.field("beat_sigma_s", c.beat_sigma_s, positive());
  v.field("dmss_window", c.dmss_window, between(3, 100000));
  v.field("dmss_max_lag", c.dmss_max_lag, between(0, 100000));
  v.field("bootstrap", c.bootstrap, between(0, 1000000));
  v.field("seed", c.seed);
  v.field("contact_height_m", c.contact_height_m, positive());
  v.field("contact_speed_mps", c.contact_speed_mps, positive());
  v.field("genea_bin_width", c.genea_bin_width, positive());
  v.field("genea_bin_max", c.genea_bin_max, positive());
  v.field("genea_literal", c.genea_literal);
}

void visit(FieldVisitor& v, StreamConfig& c) {
  v.field("hop_s", c.hop_s, positive());
  v.field("max_hop_s", c.max_hop_s, positive());
  v.field("margin_s", c.margin_s, at_least(0));
  v.field("ddim_steps", c.ddim_steps, between(0, 100000));
  v.field("min_ddim_steps", c.min_ddim_steps, between(1, 100000));
  v.field("threads", c.threads, between(0, 4096));
}

template <typename Section>
void section(FieldVisitor& v, const char* key, Section& s) {
  v.section(key, [&s](FieldVisitor& inner) { visit(inner, s); });
}

}  // namespace

void visit_config(FieldVisitor& v, Config& config) {
  section(v, "run", config.run);
  section(v, "runtime", config.runtime);
  section(v, "data", config.data);
  section(v, "audio", config.audio);
  section(v, "model", config.model);
  section(v, "diffusion", config.diffusion);
  section(v, "train", config.train);
  section(v, "infer", config.infer);
  section(v, "agent", config.agent);
  section(v, "eval", config.eval);
  section(v, "stream", config.stream);
}

void validate_config(const Config& c) {
  auto fail = [&](const std::string& what) { throw ConfigError(c.source_file + ": " + what); };
  if (c.model.hidden % c.model.heads != 0) {
    fail("model.heads: " + std::to_string(c.model.heads) + " does not divide model.hidden " +
         std::to_string(c.model.hidden));
  }
  if (c.infer.ddim.hop > c.data.clip_frames) {
    fail("infer.hop: " + std::to_string(c.infer.ddim.hop) + " exceeds data.clip_frames " +
         std::to_string(c.data.clip_frames));
  }
  // A live round's new frames must leave a known prefix in the window (infer/live.h).
  const double window_s = static_cast<double>(c.data.clip_frames) / c.data.fps;
  for (const auto& [key, v] : {std::pair<const char*, double>{"stream.hop_s", c.stream.hop_s},
                               {"stream.max_hop_s", c.stream.max_hop_s}})
    if (v >= window_s)
      fail(
          fmt::format("{}: {} s is not shorter than the model's window (data.clip_frames / "
                      "data.fps = {} s)",
                      key, v, window_s));
  if (c.eval.dmss_max_lag >= c.eval.dmss_window)
    fail("eval.dmss_max_lag: " + std::to_string(c.eval.dmss_max_lag) +
         " must be below eval.dmss_window " + std::to_string(c.eval.dmss_window));
  for (const auto& [module, variant] : c.agent.module_variants) {
    if (variant != "baseline" && variant != "stepwise" && variant != "full")
      fail("agent.module_variants." + module + ": expected baseline|stepwise|full, got '" +
           variant + "'");
  }
  if (c.agent.backend == "mock" && c.agent.mock_file.empty())
    fail("agent.mock_file: the mock backend needs a file of scripted replies");
  if (c.agent.backend == "openai" && c.agent.base_url.empty())
    fail("agent.base_url: the openai backend needs an endpoint");
  if (c.data.clip_frames > c.model.max_frames) {
    fail("model.max_frames: " + std::to_string(c.model.max_frames) + " is below data.clip_frames " +
         std::to_string(c.data.clip_frames));
  }
}

std::string run_dir(const Config& config) {
  return config.run.dir.empty() ? "runs/" + config.run.name : config.run.dir;
}

const char* mode_name(RootDecode m) { return name_in(kRootDecodeNames, m); }
const char* mode_name(GuidanceMode m) { return name_in(kGuidanceNames, m); }
const char* mode_name(GuidanceCarry m) { return name_in(kCarryNames, m); }
const char* mode_name(HeadAxisMode m) { return name_in(kHeadAxisNames, m); }
const char* mode_name(StillJoints m) { return name_in(kStillJointsNames, m); }
const char* mode_name(EnergyMode m) { return name_in(kEnergyNames, m); }

}  // namespace sa
