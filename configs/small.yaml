# A small configuration for CPU work and tests: the same code, smaller sizes.
base: base.yaml
run:
  name: small
model:
  hidden: 128
  blocks: 2
  heads: 4
  ff_mult: 2
train:
  batch_size: 16
  steps: 300
  lr: 5.0e-4
  checkpoint_every: 100
  log_every: 10
  val_every: 50
