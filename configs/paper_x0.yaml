# The paper's model sizes and training settings with the objective that learns at a small
# budget: the network predicts the clean motion x0 (as MDM and EDGE do) with auxiliary losses
# on it, EMA weights for sampling and a decoded root (see configs/small.yaml and docs/training.md,
# "Objectives" table for the measurements behind each choice).
base: paper.yaml
run:
  name: paper_x0
diffusion:
  prediction: x0
train:
  warmup_steps: 1000
  lr_schedule: cosine
  ema: 0.999
  loss_velocity: 1.0
  loss_fk: 20.0
  loss_fk_velocity: 1.0
  loss_foot: 5.0
  loss_root_consistency: 20.0
  normalisation: floor
  std_floor: 0.1
infer:
  ddim_steps: 20
  cfg_scale: 2.0
  cfg_min_t: 300
  root_decode: blend
