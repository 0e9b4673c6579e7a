# The paper's settings (sections "Settings" and appendix "Model Architecture").
base: base.yaml
run:
  name: paper
model:
  hidden: 1280
  blocks: 6
  heads: 8
diffusion:
  steps: 1000
train:
  lr: 1.0e-4
  epochs: 300
  batch_size: 64
  cond_dropout: 0.2
