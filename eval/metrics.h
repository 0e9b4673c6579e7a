// The per-clip motion metrics (eval/README.md has every definition, parameter and unit).
// Positions are [frames, 3J] world joint positions in metres (row f: joint j at 3j..3j+2),
// Y up, at `fps`.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "data/motion/joint_sets.h"
#include "data/motion/motion.h"

namespace sa::eval {

using Positions = Eigen::MatrixXd;

Positions positions_of(const Motion& motion);

struct BeatAlignOptions {
  double sigma_s = 0.1;           // the Gaussian's width
  double smooth_s = 0.05;         // Gaussian smoothing of the speed curve before finding minima
  double min_separation_s = 0.2;  // beats closer than this keep the first
};

// Motion beats: local minima of the upper-body joints' mean speed (smoothed), seconds.
std::vector<double> motion_beats(const Positions& p, const std::vector<int>& joints, double fps,
                                 const BeatAlignOptions& o = {});
// Audio onsets: local maxima of an onset-strength curve sampled at `rate` Hz that exceed its
// mean + 1 std, at least min_separation_s apart; seconds.
std::vector<double> audio_onsets(const std::vector<double>& strength, double rate,
                                 const BeatAlignOptions& o = {});
// Mean over motion beats of exp(-d^2 / 2 sigma^2), d the distance to the nearest onset; in
// [0, 1]; 0 when there are no beats or no onsets.
double beat_align(const std::vector<double>& beats, const std::vector<double>& onsets,
                  const BeatAlignOptions& o = {});

struct DmssOptions {
  int window = 30;  // T
  int max_lag = 5;  // L
};
// Per-joint speed curves [frames - 1, |joints|] (m/frame).
Eigen::MatrixXd joint_speeds(const Positions& p, const std::vector<int>& joints);
// DMSS of two people's upper-body speed curves: per window of T frames, the maximum over
// lags tau in [-L, L] of the Pearson correlation between I[tau-shifted] and II[-tau-shifted]
// (both z-scored per joint over the window, correlation pooled over joints), averaged over
// the windows (stride T); in [-1, 1].
double dmss(const Eigen::MatrixXd& speeds_a, const Eigen::MatrixXd& speeds_b,
            const DmssOptions& o = {});

struct FootSkateOptions {
  double contact_height_m = 0.05;  // above the foot's lowest height in the clip
  double contact_speed_mps = 0.5;  // vertical speed below this
};
// Mean horizontal speed (m/s) of the feet over the frames each is in contact; 0 without contact.
double foot_skate(const Positions& p, const int feet[2], double fps,
                  const FootSkateOptions& o = {});

// Kinematics as the GENEA numerical evaluations report them (Kucherenko et al. 2023): the mean
// magnitude over all joints and frames of the second (acceleration, m/s^2) or third (jerk,
// m/s^3) finite difference of the joint positions. 0 for clips too short to difference.
double mean_acceleration(const Positions& p, double fps);
double mean_jerk(const Positions& p, double fps);

// Kinetic features of one clip: per joint, mean squared horizontal speed, mean squared vertical
// speed (m^2/s^2) and mean acceleration magnitude (m/s^2): 3J values.
Eigen::VectorXd kinetic_features(const Positions& p, double fps);
// Div_k as audio2photoreal computes it (its utils/eval.py `var_k`): the variance over time of
// each pose parameter, averaged over the parameters. Here the parameters are the clip's local
// joint rotations as rotation vectors (radians; every joint but the root, whose rotation is the
// person's facing), so the value is in rad²: how far the pose wanders within the clip.
double div_k(const Motion& clip);

// Div_kinetic (this project's earlier Div_k): the mean Euclidean distance between every pair of
// the rows of `features` [N, K] (kinetic_features), after standardising each column by `mean`
// and `std` (the real clips' statistics, the std floored at a tenth of its mean over columns);
// per row: its mean distance to the others. How different the clips are from each other.
std::vector<double> div_kinetic(const Eigen::MatrixXd& features, const Eigen::VectorXd& mean,
                                const Eigen::VectorXd& std);

// FDD frame features: for every frame, the distances between each of person I's key joints and
// each of person II's (|key|^2 values, metres).
Eigen::MatrixXd distance_matrices(const Positions& a, const Positions& b,
                                  const std::vector<int>& key);

}  // namespace sa::eval
