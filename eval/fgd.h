// The FGD feature extractor: a convolutional motion autoencoder over fixed windows of motion
// features (eval/README.md). Windows of eval.fgd_window frames (hop eval.fgd_hop), each
// canonicalised to start at the origin facing +X, as motion features (data/motion/features.h),
// normalised by the training windows' mean and std. Encoder: two temporal convolutions of
// kernel 4, stride 2 (written as unfold + linear, see model/denoiser.h), SiLU, then a linear
// map of the flattened result to the latent; decoder: a two-layer MLP back to the window.
// FGD = the Fréchet distance of the latents of real and generated windows.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "core/config.h"
#include "data/motion/features.h"
#include "data/motion/motion.h"

namespace sa::eval {

struct FgdInfo {
  int window = 60, hop = 30, latent = 64, motion_dim = 0;
  double reconstruction_mse = 0;  // normalised units, on the held-out windows
  double baseline_mse = 1;        // predicting the mean window (normalised units)
  int64_t steps = 0, windows = 0;
};

class FgdExtractor {
 public:
  // Loads a trained extractor; throws InputError naming the file.
  explicit FgdExtractor(const std::string& path);
  // An untrained extractor of that shape (benchmarks; normalisation 0 / 1).
  explicit FgdExtractor(const FgdInfo& info);
  ~FgdExtractor();
  FgdExtractor(FgdExtractor&&) noexcept;
  const FgdInfo& info() const;
  // Latents [windows, latent] of the windows of a motion.
  Eigen::MatrixXd encode(const Motion& motion, const Eigen::Vector3d& forward_local) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The windows of a motion as features [windows][window * D] (see above).
std::vector<FeatureMatrix> motion_windows(const Motion& motion, int window, int hop,
                                          const Eigen::Vector3d& forward_local);

// `socialagent train-fgd`: trains on the store's train-split clips, reports the
// reconstruction error on its val split (or a held-out tenth), writes the extractor to
// eval.fgd_extractor (default <run.dir>/fgd_extractor.pt) and returns its info.
FgdInfo train_fgd_extractor(const Config& config);

std::string fgd_extractor_path(const Config& config);

}  // namespace sa::eval
