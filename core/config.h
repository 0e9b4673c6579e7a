// Typed, validated configuration. YAML files under configs/ (with `base:` inheritance and
// `--set a.b=v` overrides) become a Config through load_config(); nothing below the loader
// sees YAML. Defaults are the paper's values where the paper gives one (generation's exceptions:
// core/infer_options.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config_visitor.h"
#include "core/infer_options.h"

namespace sa {

struct RunConfig {
  std::string name = "default";
  std::string dir;  // default: runs/<name>
};

struct RuntimeConfig {
  int threads = 0;  // LibTorch intra-op threads; 0 = available_threads() (core/runtime.h)
  std::string device = "auto";  // auto | cpu | cuda
  int64_t seed = 0;             // seeds every RNG of the project
  std::string log_level = "info";
};

// Motion data (paper appendix "Data Process": 5 s clips at 30 fps).
struct DataConfig {
  std::string manifest;
  std::string store;
  int fps = 30;
  int clip_frames = 150;
  int stride_frames = 30;
  bool mirror = true;
  double val_fraction = 0.1;   // sessions held out for validation
  double test_fraction = 0.1;  // sessions held out for testing
  // Extra left/right joint pairs for mirroring that the name rules do not find.
  std::map<std::string, std::string> mirror_pairs;
  // The features' root (data/motion/feature_rig.h): auto = the topmost joint whose rotation varies
  // over the data; or a joint name.
  std::string root_joint = "auto";
  // Motion state thresholds when a dataset has no annotations (data/motion/motion_state.h).
  double walk_speed = 0.25;  // m/s of horizontal root speed above which a frame is `walk`
  double sit_height = 0.65;  // fraction of the standing hip height below which it is `sit`
  // A person whose audio and motion durations differ by more than this is refused; within it
  // the longer one is trimmed to the shorter and the cut is logged.
  double max_length_mismatch_s = 1.0;
};

// Audio features (paper appendix "Data Process"); `mel` is the fallback without WavLM weights.
struct AudioConfig {
  std::string features = "mel";  // mel | wavlm
  std::string wavlm_dir;         // Hugging Face folder: config.json + model.safetensors
  int wavlm_layer = -1;          // -1 = the last layer
  std::string cache_dir;         // default: <store dir>/audio_cache
  int sample_rate = 16000;
  // Three turn-taking columns after each track's features (data/audio/turn_features.h): the
  // partner's pauses, as the model sees them, time a listener's nod.
  bool turn_features = false;
  // ... and the time since the last stretch ended as a bank of bumps too (ten more columns): the
  // generator's nods timed to the partner's pauses (recall 3-5x chance on a pause-cued corpus),
  // at a cost in gaze and FGD (docs/evaluation.md "A corpus the director was not written for").
  bool turn_bank = false;
};

// The denoiser (paper "Settings" and appendix "Model Architecture": 6 blocks, 8 heads,
// hidden 1280, window K = 150).
struct ModelConfig {
  int hidden = 1280;
  int blocks = 6;
  int heads = 8;
  int ff_mult = 4;     // feed-forward width = ff_mult * hidden
  int cnn_kernel = 3;  // the temporal CNN front end: two 1-D convolutions of this kernel
  // The output layer over this many frames (a 1-D convolution, zero-initialised like the
  // per-frame layer it replaces): each frame's motion from its neighbours' features too.
  // 1 = per frame (the paper's).
  int output_kernel = 1;
  // Condition on where the partner stands (model/condition_encoder.h): the partner's root in
  // the person's own frame at the window's first frame, so that the model can turn toward them.
  // false: no such input (the paper's model; the checkpoints trained before it).
  bool partner_condition = false;
  // Each audio column standardised (its mean and std over the training clips, kept in the
  // checkpoint) before the condition's MLP: 0-1 turn-taking columns beside log-mel bands of
  // std 5-9 (model/condition_encoder.h). false: raw features (the checkpoints trained before it).
  bool audio_norm = false;
  // Condition on how much the person moves in the clip (model/condition_encoder.h
  // motion_energy: the arms' mean frame-to-frame change): what the audio leaves open,
  // given in training (dropped with train.energy_dropout) and drawn from the training clips'
  // at generation (infer.energy). false: no such input (the checkpoints trained before it).
  bool energy_condition = false;
  // Self-conditioning (Chen et al. 2022, "Analog Bits"): the network also reads its own estimate
  // of the clean motion from the sampler's previous step (zeros at the first), beside x_t. In
  // training a share of the batch (train.self_condition_rate) gets the estimate of a first pass
  // without gradients. false: x_t alone (the checkpoints trained before it).
  bool self_condition = false;
  // The known frames given clean: a round continues the last one's frames, and the network reads
  // them as they are (not noised to the step's level, as inpainting by replacement gives them)
  // with a flag per frame that says which are known. In training a share of the clips
  // (train.prefix_rate) gets a known prefix of 1 to K - 1 frames. false: the known frames noised
  // and replaced at each step (the paper's inpainting; the checkpoints trained before it).
  bool prefix_condition = false;
  // The partner's motion as the sampler holds it (Denoiser::forward partner_x): beside x_t, the
  // partner's own noisy motion at the same step, with a flag that says it is given. Both people
  // of a round are denoised together, so a listener can follow what the speaker's hands do (a
  // listener who repeats the partner's strokes). In training the partner's clip of the same
  // frames, noised with its own draw; dropped with train.partner_motion_dropout and where the
  // clip has no partner. false: each person from the audio alone (the checkpoints before it).
  bool partner_motion = false;
  // A learned skip from x_t to the output: each output channel adds x_t's times a gain that the
  // condition (the diffusion step among it) sets, zero-initialised. At low noise the network can
  // then return what it is given, where its path through the front end and the blocks does not
  // (docs/generation.md "The seams"). false: the checkpoints trained before it.
  bool x_skip = false;
  double dropout = 0.0;  // attention and feed-forward dropout
  int max_frames = 150;  // the longest window (learned positional embedding)
};

// The diffusion process (paper "Full-body Motion Diffusion Model": T = 1000).
struct DiffusionConfig {
  int steps = 1000;
  std::string schedule = "linear";  // linear | cosine
  double beta_start = 1e-4;
  double beta_end = 0.02;
  // What the network predicts (model/prediction.h): eps (the paper's noise), x0 (the clean
  // motion, as MDM and EDGE) or v (Salimans & Ho 2022: sqrt(abar) eps - sqrt(1 - abar) x0).
  std::string prediction = "eps";
};

// Training (paper "Settings": lr 1e-4, condition dropout p = 0.2).
struct TrainConfig {
  int batch_size = 32;
  int64_t steps = 1000;
  int epochs = 0;  // when > 0, overrides steps
  double lr = 1e-4;
  double weight_decay = 0.0;
  double grad_clip = 1.0;     // max gradient norm; 0 = off
  double cond_dropout = 0.2;  // each audio stream dropped independently (CFG)
  // Both streams dropped together with this probability besides (CFG's unconditional pass
  // drops both: with it, P(both) = b + (1 - b) cond_dropout²; 0.04 at b = 0).
  double cond_dropout_both = 0.0;
  // With model.partner_condition: the partner's place dropped with this probability (the
  // model also learns to move without knowing it: the generator without a director).
  double partner_dropout = 0.2;
  // With model.energy_condition: the clip's energy dropped with this probability (the model also
  // moves without being told how much: infer.energy: off).
  double energy_dropout = 0.2;
  // With model.self_condition: the share of training samples given the network's own estimate
  // (the rest get zeros, as the sampler's first step does).
  double self_condition_rate = 0.5;
  // With model.prefix_condition: the share of training clips given a known prefix (its length
  // drawn uniformly from 1 to K - 1 frames); the rest have none, as a conversation's first round.
  double prefix_rate = 0.5;
  // With model.partner_motion: the share of training clips whose partner's motion is not given
  // (the flag off, zeros), so that the model also generates a person alone.
  double partner_motion_dropout = 0.1;
  // The share of training samples whose diffusion step is drawn from [0, low_t_max) instead of
  // [0, T): more of the training at the low noise where the sampler's last steps make the output
  // (the network's estimate of frames it is nearly given). 0 = every step uniform.
  double low_t_share = 0.0;
  int low_t_max = 100;
  double ema = 0.0;  // EMA decay of the weights; 0 = off (e.g. 0.999)
  // Learning rate: linear warm-up over warmup_steps, then constant or cosine decay to 0.
  int64_t warmup_steps = 0;
  std::string lr_schedule = "constant";  // constant | cosine
  // Auxiliary losses on the predicted clean motion (train/losses.h), each weighted; 0 = off.
  double loss_velocity = 0.0;         // frame differences of the normalised features
  double loss_acceleration = 0.0;     // second frame differences of the normalised features
  double loss_fk = 0.0;               // joint positions through forward kinematics (metres)
  double loss_fk_velocity = 0.0;      // joint velocities through forward kinematics (m/s)
  double loss_fk_acceleration = 0.0;  // joint accelerations through forward kinematics (m/s^2)
  // Both acceleration terms only for the samples drawn at a diffusion step t below this (the
  // low-noise steps, where the output's frame-to-frame jitter is made); 0: at every step.
  int64_t loss_acceleration_max_t = 0;
  double loss_foot = 0.0;              // foot velocity where the data's feet are in contact
  double loss_floor = 0.0;             // foot points sunk under the floor (or the data's own)
  double loss_root_consistency = 0.0;  // root position differences = root displacement channel
  // The head's world rotation (its matrix, about rad^2) and its rate of change ((rad/s)^2):
  // a nod moves the head's joints by centimetres, so the position terms hardly see it.
  double loss_head = 0.0;
  double loss_head_velocity = 0.0;
  double min_snr_gamma = 0.0;  // min-SNR-gamma timestep weighting (Hang et al. 2023); 0 = off
  // Feature normalisation (train/normalisation.h): dim = per-dimension std; group = one std
  // per joint (its 3 rotation channels) and per root channel group; floor = per-dimension std
  // floored at std_floor x its group's mean std.
  std::string normalisation = "dim";  // dim | group | floor
  double std_floor = 0.1;
  int64_t checkpoint_every = 500;
  int64_t log_every = 10;
  int64_t val_every = 100;  // 0 = only at the end
  int val_batches = 8;
  bool amp = false;     // bf16 autocast on CUDA
  int cache_mb = 4096;  // load the store into memory when it is smaller than this
  // TensorBoard event files in <run>/tb beside metrics.jsonl (train/tensorboard/event_writer.h).
  bool tensorboard = true;
};

// Generation: one struct per stage, core/infer_options.h.

// The Social Agent director (paper "LLM-based Social Agent System"); agent/README.md.
struct AgentConfig {
  // auto: `openai` when base_url is set, else the offline `rules` director.
  std::string backend = "auto";  // auto | openai | rules | mock
  std::string base_url;          // OpenAI-compatible endpoint, e.g. http://127.0.0.1:8080/v1
  std::string model = "gpt-4o";
  std::string api_key_env = "OPENAI_API_KEY";  // the variable holding the key (never logged)
  std::string cache_dir;                       // default: <run.dir>/llm_cache
  bool cache = true;
  std::string prompt_variant = "full";  // baseline | stepwise | full
  // Per-module prompt variant overrides, e.g. {gaze: baseline}.
  std::map<std::string, std::string> module_variants;
  std::string prompts_dir;  // default: the source tree's prompts/
  double temperature = 0.0;
  double timeout_s = 120.0;
  double connect_timeout_s = 10.0;
  int max_tokens = 1024;        // every request's completion limit (a reply cut by it is re-asked)
  double round_budget_s = 300;  // one round's LLM time; over it: no adjustment for that round
  int max_retries = 4;          // retries after the first try on 429, 5xx and network errors
  double retry_base_s = 1.0;    // backoff base: base * 2^attempt, with jitter
  double retry_max_s = 30.0;
  std::string mock_file;  // scripted replies for the `mock` backend
  // Ablation switches (paper "Architecture of Social Agent System").
  bool enabled = true;  // false: no director at all, as `generate --no-agent` (the generator)
  bool scene_designer = true;
  bool dynamic_controller = true;  // false = w/o DCA
  bool spatial_predictor = true;
  bool gesture_predictor = true;
  bool gaze_predictor = true;
  // The rules director's nods (agent/README.md "Nods"): pause, where the speaker's phrase ends
  // (a word followed by a pause, from the transcript's word times or voice activity), as
  // listeners backchannel at such places; words, at the speaker's affirming words and the
  // listener's own backchannel words (one a round); both.
  std::string nod_cue = "pause";
  bool decision_integrator = true;
  bool visual_descriptor = false;  // needs a vision-capable model
  std::string vision_model;        // default: agent.model
  // Word-level transcription (OpenAI-compatible /audio/transcriptions); empty = off.
  std::string asr_base_url;
  std::string asr_model = "whisper-1";
};

// Evaluation (paper "Quantitative Evaluation"; eval/README.md defines every metric).
struct EvalConfig {
  std::string fgd_extractor;  // default: <run.dir>/fgd_extractor.pt
  int fgd_window = 60;        // frames per FGD window (2 s at 30 fps)
  int fgd_hop = 30;
  int fgd_latent = 64;
  int64_t fgd_steps = 1500;
  int fgd_batch = 64;
  double fgd_lr = 1e-3;
  // The split evaluate scores: test (reported figures), or val (choosing a setting: the test
  // split is measured once, with the setting chosen; the FGD extractor trains on val too).
  std::string split = "test";
  int clip_frames = 150;           // the clip the per-clip values are over (5 s at 30 fps)
  double beat_sigma_s = 0.1;       // BeatAlign's Gaussian width
  int dmss_window = 30;            // T
  int dmss_max_lag = 5;            // L
  int bootstrap = 1000;            // resamples for the 95% intervals
  int64_t seed = 0;                // the bootstrap's seed
  double contact_height_m = 0.05;  // foot skating: contact below this above the clip's lowest
  double contact_speed_mps = 0.5;  // and vertical speed below this
  // `evaluate --genea` (eval/genea.h): the histograms' bin width (cm/s, cm/s²; GENEA's
  // published tables use 0.05) and last edge.
  double genea_bin_width = 0.05;
  double genea_bin_max = 49;
  // GENEA's scripts to the letter (eval/genea.h GeneaOptions::literal): the last frame dropped
  // as PyMO's down-sampler does, the histograms over columns [:, 8:].
  bool genea_literal = false;
};

// `socialagent stream` (infer/live.h): the new frames per round, the longest hop it falls back
// to when rounds fall behind, the audio before the window the features are computed over.
struct StreamConfig {
  double hop_s = 0.7;      // new frames per round (infer/live.h)
  double max_hop_s = 2.0;  // the falling-back hop's limit
  double margin_s = 1.0;   // audio before the window the features are computed over
  // DDIM steps a live round takes (0: infer.ddim_steps), and the fewest a falling-back stream
  // goes down to before it lengthens the hop.
  int ddim_steps = 0;
  int min_ddim_steps = 4;
  // LibTorch intra-op threads while streaming (0: runtime.threads). One: on 2 cores it was the
  // faster (a round 0.068 s against 0.092 s at 2), and with the cores shared (the live page's
  // browser, busy processes) the two threads' rounds waited for each other (docs/performance.md).
  int threads = 1;
};

struct Config {
  RunConfig run;
  RuntimeConfig runtime;
  DataConfig data;
  AudioConfig audio;
  ModelConfig model;
  DiffusionConfig diffusion;
  TrainConfig train;
  InferConfig infer;
  AgentConfig agent;
  EvalConfig eval;
  StreamConfig stream;

  std::string source_file;  // the top config file it was loaded from
};

// Describes every field of `config` to `v` (the schema, in one place).
void visit_config(FieldVisitor& v, Config& config);

// Checks the rules that join several keys (model.heads divides model.hidden, ...); throws
// ConfigError naming the key.
void validate_config(const Config& config);

// Parses YAML text (e.g. a checkpoint's resolved config); `name` stands for the file in errors.
Config parse_config_text(const std::string& yaml, const std::string& name);

// Loads `path` with its bases and applies `overrides` ("a.b.c=value"); throws ConfigError or
// InputError naming the file, key path and value.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved config as YAML that load_config reads back to the same Config.
std::string dump_config(const Config& config);

// The directory of the run: run.dir, or runs/<run.name> when empty.
std::string run_dir(const Config& config);

}  // namespace sa
