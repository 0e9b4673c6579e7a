# The objective at one training budget (docs/training.md "Objectives"): what the network predicts, the
# auxiliary losses on its clean motion, EMA weights, and at sampling the CFG scale and the
# DDIM step count. Runs that differ only in sampling share one model; each training variant
# (prediction x losses x EMA: 12) trains its own under runs/sweeps/objective/models/ at the
# base config's budget (configs/quickstart.yaml: 1600 steps, about 6 minutes each on 2 cores),
# so the whole sweep is 12 trainings and 48 test-split generations. Needs the quickstart's
# corpus, store and FGD extractor (scripts/quickstart.sh).
sweep:
  name: objective
  config: ../configs/quickstart.yaml
  set: [infer.video=false]
  axes:
    - key: diffusion.prediction
      values: [eps, x0, v]
    - name: losses
      variants:
        none: [train.loss_velocity=0, train.loss_fk=0, train.loss_fk_velocity=0,
               train.loss_foot=0, train.loss_root_consistency=0]
        recipe: []
    - key: train.ema
      values: [0.0, 0.99]
    - key: infer.cfg_scale
      values: [1.0, 2.0]
    - key: infer.ddim_steps
      values: [20, 200]
