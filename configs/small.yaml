# A small configuration for CPU work and tests: the same code, smaller sizes.
base: base.yaml
run:
  name: small
train:
  batch_size: 16
  steps: 300
  checkpoint_every: 100
