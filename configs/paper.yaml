# The paper's settings (section "Settings").
base: base.yaml
run:
  name: paper
train:
  batch_size: 64
