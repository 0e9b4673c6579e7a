# The quickstart's data job: a two-person demo session -> HDF5 clip store.
base: small.yaml
run:
  name: quickstart
data:
  manifest: runs/quickstart/data/manifest.yaml
  store: runs/quickstart/clips.h5
  stride_frames: 15
  val_fraction: 0
  test_fraction: 0
