# The paper's settings (sections "Settings" and appendix "Model Architecture"), as written:
# the noise (eps) objective of section "Full-body Motion Diffusion Model", 200 DDIM steps and
# CFG 2. Kept so the paper's model can be reproduced; at a small budget eps-prediction samples
# noise (docs/training.md, "Objectives"), and configs/paper_x0.yaml is the same model with the
# objective that learns.
base: base.yaml
run:
  name: paper
model:
  hidden: 1280
  blocks: 6
  heads: 8
diffusion:
  steps: 1000
  prediction: eps
train:
  lr: 1.0e-4
  epochs: 300
  batch_size: 64
  cond_dropout: 0.2
infer:
  ddim_steps: 200
  cfg_scale: 2.0
  # The paper's sampler has no round join and no clamp of the predicted motion, and guides by
  # gradient steps on the constraints' loss (OmniControl-style); base.yaml's defaults are the
  # project's (project guidance, a 15-frame join, the clamp at 6).
  guidance: gradient
  join_frames: 0
  clamp_x0: 0
