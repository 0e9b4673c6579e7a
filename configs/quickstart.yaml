# The quickstart: a two-person demo session -> clip store -> small model -> generation.
base: small.yaml
run:
  name: quickstart
data:
  manifest: runs/quickstart/data/manifest.yaml
  store: runs/quickstart/clips.h5
  stride_frames: 15
  val_fraction: 0
  test_fraction: 0
train:
  steps: 600
  checkpoint_every: 200
infer:
  ddim_steps: 50
  state: walk        # the demo capture walks
