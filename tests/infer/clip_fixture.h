// Real clips of a store for the guidance tests (no trained model needed): the fixture dataset
// preprocessed into a store, its skeleton and the body's rest facing.
#pragma once

#include <memory>

#include "data/dataset/preprocess.h"
#include "data/motion/fk_torch.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "train/clip_dataset.h"

namespace sa::test {

struct ClipFixture {
  TempDir dir;
  std::unique_ptr<ClipDataset> data;
  Skeleton skeleton;
  Eigen::Vector3d forward;
  ClipFixture() {
    Config c;
    c.data.manifest = make_generic_dataset(dir / "data", 1);
    c.data.store = dir / "store.h5";
    c.data.val_fraction = c.data.test_fraction = 0;
    preprocess(c);
    data = std::make_unique<ClipDataset>(c.data.store, 100);
    skeleton = store_skeleton(data->meta());
    forward = skeleton_forward(skeleton, find_mirror_pairs(skeleton));
  }
};

// Joint j's world position in an FK result: person p, frame f.
inline Eigen::Vector3d joint_position(const FkResult& fk, int p, int f, int j) {
  auto v = fk.positions[p][f][j];
  return Eigen::Vector3d(v[0].item<double>(), v[1].item<double>(), v[2].item<double>());
}

}  // namespace sa::test
