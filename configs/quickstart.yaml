# The quickstart: a synthetic corpus -> clip store -> the small model -> a directed two-minute
# conversation -> metrics on the test split -> an HTML report (scripts/quickstart.sh).
base: small.yaml
run:
  name: quickstart
data:
  manifest: runs/quickstart/corpus/manifest.yaml
  store: runs/quickstart/clips.h5
  val_fraction: 0.15   # 2 of the 12 sessions
  test_fraction: 0.25  # 3: stratified by dominant state, one standing, one sitting, one walking
train:
  steps: 3000            # 9-15 min here (3.4-5.9 steps/s); val loss 0.069 at 3000 steps
  checkpoint_every: 1000
  val_every: 500
eval:
  fgd_steps: 400
