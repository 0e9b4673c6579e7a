# Classifier-free guidance scale lambda (paper "Settings": 2).
sweep:
  name: cfg
  config: ../configs/quickstart.yaml
  set: [infer.video=false]
  axes:
    - key: infer.cfg_scale
      values: [1.0, 2.0, 3.0]
