# Control scope tau (paper "Interaction Guidance Strategy"): 100%, 80%, 50% of the denoising
# steps guided. Needs the base config's trained checkpoint (scripts/quickstart.sh makes one).
sweep:
  name: tau
  config: ../configs/quickstart.yaml
  set: [infer.video=false]
  seeds: [0]
  axes:
    - key: infer.tau
      values: [1.0, 0.8, 0.5]
