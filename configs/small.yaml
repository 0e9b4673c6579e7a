# A small configuration for CPU work and tests: the same code, smaller sizes, and the objective
# that learns at a CPU budget (docs/training.md "Objectives": measured on the quickstart's corpus, each
# choice against the one before it, generated/real mean joint acceleration and jerk through
# forward kinematics, FGD).
base: base.yaml
run:
  name: small
audio:
  # The partner's pauses as the model sees them (data/audio/turn_features.h): voice activity, the
  # stretch's length, the time since it ended, and the time since the last end as a bank of
  # bumps that runs on through the speech after it. On the validation split of a corpus whose
  # listeners nod into pauses (scripts/pause_corpus.sh, seed 0), with model.audio_norm: the
  # generator's nods timed (recall 0.67, chance 0.11; 9.6 nods a listening minute, real 10.9),
  # against 0.19 (chance 0.04) and 2.0 a minute with the three columns alone; gaze at the
  # partner 0.57 of listening frames against 0.77 (real 0.72): docs/evaluation.md "A corpus the
  # director was not written for".
  turn_features: true
  turn_bank: true
model:
  hidden: 128
  blocks: 2
  heads: 4
  ff_mult: 2
  # The output over 21 frames (0.7 s), each frame's motion from its neighbours' features: on the
  # validation splits of both corpora (s02, s03; seed 0) the raw output's jerk inside the rounds
  # 6.27x -> 3.63x and 5.54x -> 2.86x real, FGD summed over both corpora and systems 15.2 -> 9.1
  # against 5 frames (9: 13.2, 15: 10.8); the pause corpus's generator's hands p90 1.14x -> 0.69x
  # real (docs/generation.md "The output over 21 frames").
  output_kernel: 21
  partner_condition: true    # where the partner stands: heads turn toward them (docs/generation.md)
  audio_norm: true           # each audio column standardised: the 0-1 turn columns beside log-mel
                             # bands of std 5-9 were hardly read (nod recall 0.02 -> 0.67, above)
  # The network reads its own last estimate beside x_t (train.self_condition_rate 0.5): on the
  # validation splits of both corpora (s02, s03; seed 0) the quickstart corpus's strokes are
  # made whole (hands raised fully 8.2 -> 14.5 times a minute, the real 14.0; p90 speed 0.70x ->
  # 1.11x real) and FGD summed over both corpora and systems 17.9 -> 15.2, at 1.38x the real body
  # speed where it was 1.00x (docs/generation.md "Strokes made half-way").
  self_condition: true
diffusion:
  prediction: x0             # eps at this budget samples noise: 308x real acceleration
train:
  batch_size: 16
  steps: 300
  lr: 1.0e-3
  warmup_steps: 100
  lr_schedule: cosine
  ema: 0.99                  # generation samples with the EMA weights
  cond_dropout_both: 0.1     # both audio streams together (CFG's unconditional pass): same FGD
                             # at CFG 1.75, the unguided sample's FGD 51 -> 29 (docs/training.md)
  loss_velocity: 1.0         # frame differences of the normalised features
  loss_fk: 20.0              # joint positions (m^2)
  loss_fk_velocity: 1.0      # joint velocities ((m/s)^2): jerk 3.9x -> 2.5x real
  loss_foot: 5.0             # foot speed at the data's contacts ((m/s)^2)
  # The foot points' squared sinking under the floor, or under the data's own lowest point (m^2;
  # train/losses.h). On both corpora's validation splits (s02, s03), two trainings each (seeds 0
  # and 1), each sampled twice and scored together: FGD summed over both corpora and both systems
  # 8.19 against 8.30 without it (the two trainings' mean; the training spread alone is 7.7 to
  # 8.9), the raw frames with a foot point under -0.5 cm 0.0-1.4% against 0.0-11.4%, foot skate
  # 0.020-0.032 against 0.026-0.035 m/s (docs/generation.md "The network's own feet").
  loss_floor: 100.0
  loss_root_consistency: 20.0
  normalisation: floor       # vs dim: FGD 7.4 -> 6.6, jerk 3.1x -> 2.8x
  std_floor: 0.1
  checkpoint_every: 100
  log_every: 10
  val_every: 50
infer:
  # Chosen on the validation splits of both corpora (s02, s03; seed 0; docs/generation.md
  # "Strokes: chosen on validation"): CFG 2 and 50 steps gave the quickstart corpus's hands
  # their 90th-percentile speed (0.72x -> 0.96x real, FGD 3.73 -> 3.40) but overshot the pause
  # corpus's (1.17x -> 1.62x, FGD 4.84 -> 6.64, nod recall 0.67 -> 0.61): summed over both
  # splits and both systems, FGD 18.2 here against 21.6 (CFG 2 at 20 steps 18.8).
  ddim_steps: 20
  cfg_scale: 1.5
  cfg_min_t: 300             # CFG only at t >= 300: jerk 3.9x -> 3.1x at the same FGD
  root_decode: drift         # against blend: the hips' acceleration 1.68x -> 1.33x real, all joints'
                             # 1.23x -> 1.18x, FGD alike (docs/generation.md, "The root's acceleration")
  # A gaze turn up to 60° in the chest, neck and head, the body (feet) only beyond: the corpus's
  # listeners turn the upper body up to 76°. At 10° (base.yaml) the guidance turned the body and,
  # seated, twisted the spine 60-100° against a model that turns its head itself: FGD 3644 -> 5.8.
  head_turn_max_deg: 60
  output_smooth_s: 0.04      # upper-body low-pass after the join: torso/arms jerk 5.3x/6.4x -> 2.95x/2.99x real
  still_smooth_s: 0.15       # still joints low-passed (below 5 deg/s): the still sessions' jerk 4.2x -> 2.0x real
  still_speed_deg_s: 5
  still_joints: all
stream:
  # Live rounds at 8 DDIM steps: over 5 min streamed from the quickstart's model (hop 0.7 s),
  # acceleration 1.04x/1.14x and jerk 1.07x/1.12x the same audio's offline 20-step `generate`,
  # with a round 0.15 s instead of 0.29 s at 20 steps (docs/generation.md, "Live").
  ddim_steps: 8
