# Defaults shared by every config; paths are relative to the working directory.
run:
  name: default
runtime:
  threads: 0        # 0 = all cores
  device: auto      # auto | cpu | cuda
  seed: 0
data:
  fps: 30           # paper appendix "Data Process": 5 s clips at 30 fps
  clip_frames: 150
  stride_frames: 30
  mirror: true
  root_joint: auto  # the features' root: the topmost joint that turns (TWH: b_root), or a name
  max_length_mismatch_s: 1.0  # audio vs motion length a person may differ by (trimmed, logged)
train:
  lr: 1.0e-4        # paper "Settings"
