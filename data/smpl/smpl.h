// SMPL-H and SMPL-X bodies (the parametric models of Seamless Interaction and of BEAT2 / EMAGE):
// their kinematic trees with the models' joint names, axis-angle poses to and from the project's
// rotations, and the rest skeleton from the user's own body-model file or a neutral one.
// Torch-free, as data/motion is. The model files are licensed to their users: none is shipped.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/motion/motion.h"
#include "data/smpl/npz.h"

namespace sa {

enum class SmplModel { kSmplH, kSmplX };

// "smplh" (52 joints: the 22 of the body, 15 per hand) or "smplx" (55: the body, the jaw, two
// eyes, 15 per hand), in the models' joint order.
const char* smpl_model_name(SmplModel model);
const std::vector<std::string>& smpl_joint_names(SmplModel model);
const std::vector<int>& smpl_parents(SmplModel model);
int smpl_joint_count(SmplModel model);
// The model with `joints` joints (52: SMPL-H, 55: SMPL-X); nullopt for any other number.
std::optional<SmplModel> smpl_model_for_joints(int joints);

// The rest joints of a body (metres, the model's frame: Y up, facing +Z, the person's left +X)
// and where they came from, for the log.
struct SmplRest {
  SmplModel model = SmplModel::kSmplX;
  std::vector<Eigen::Vector3d> joints;
  std::string source;
};

// A body-model file (SMPLH_*.npz / SMPLX_*.npz: `v_template`, `J_regressor`, `shapedirs`,
// `kintree_table`) reduced to its joints, which are linear in the shape: J_regressor ·
// (v_template + shapedirs · betas) = base + dirs · betas (metres, the model's joint order, x y
// z per joint). InputError naming the file and the key when the file is not this model's (its
// kintree_table another tree, a sparse, pickled J_regressor: save it dense).
struct SmplModelFile {
  std::string path;
  SmplModel model = SmplModel::kSmplX;
  int64_t vertices = 0;
  Eigen::VectorXd base;  // [3J]
  Eigen::MatrixXd dirs;  // [3J, K]: K shape directions (0 without `shapedirs`)
};
SmplModelFile read_smpl_model_file(const std::string& path, SmplModel model);

// Its rest joints with the take's `betas`, the first as many as the file has directions for.
SmplRest smpl_rest(const SmplModelFile& file, const std::vector<double>& betas);
SmplRest smpl_rest_from_model_file(const std::string& path, SmplModel model,
                                   const std::vector<double>& betas);
// A neutral adult's rest joints: this project's approximation of the models' proportions
// (docs/data.md "SMPL-H and SMPL-X"), not the models' own; the pelvis 0.24 m under the model's
// origin as in SMPL's mean template, so a take's translation puts it about where the model does.
SmplRest smpl_neutral_rest(SmplModel model);

// One take's body parameters: per frame and joint an axis-angle (radians), the model's
// translation (metres), the shape, the frame rate, and which frames are valid (all, unless the
// take says otherwise: Seamless' is_valid).
struct SmplTake {
  SmplModel model = SmplModel::kSmplX;
  int frames = 0;
  double fps = 30;
  std::vector<Eigen::Vector3d> axis_angle;   // [frames, joints]
  std::vector<Eigen::Vector3d> translation;  // [frames]
  std::vector<double> betas;
  std::vector<bool> valid;  // [frames]
  std::string layout;       // "beat2" or "seamless"
};

// A take from an .npz of either layout (BEAT2: `poses` [F, 165 | 156], `trans`, `betas`,
// `mocap_frame_rate`; Seamless: `smplh:global_orient`, `smplh:body_pose`,
// `smplh:left_hand_pose`, `smplh:right_hand_pose`, `smplh:translation`, `smplh:is_valid`, at
// `fps`, which Seamless does not store: 30 unless given). InputError naming the file and the key
// for a missing key, a pose width that fits no model, frames that disagree between arrays or a
// frame rate that is not a number.
SmplTake read_smpl_take(const std::string& path, double fps_if_unknown = 30);

// The take as a Motion on the SMPL tree, its joints in the order its BVH lists them (depth
// first): offsets from `rest` (in `unit` metres: 1 for m, 0.01 for cm), each joint's local
// rotation its axis-angle, the root at translation + the rest pelvis. The skeleton's End
// Sites: the head's top, the feet's toes, the fingertips.
Motion smpl_take_to_motion(const SmplTake& take, const SmplRest& rest, double unit = 1.0);

// The other way: a Motion on an SMPL tree (its joints named as smpl_joint_names, any order, in
// `unit` metres) to a take (its rest from the Motion's own offsets: the translation is the root
// minus the rest pelvis). InputError naming `what` when a joint of the model is missing.
SmplTake motion_to_smpl_take(const Motion& motion, SmplModel model, double unit,
                             const std::string& what);

// The shape parameters (as many as the model file has directions for, at most `max_betas`)
// whose rest joints come nearest, by least squares, to `rest` (metres, the model's order;
// absolute, the pelvis included); `residual` gets the largest joint's miss (metres).
std::vector<double> fit_smpl_betas(const SmplModelFile& file,
                                   const std::vector<Eigen::Vector3d>& rest, int max_betas,
                                   double* residual = nullptr);

// The rest joints of a Motion on an SMPL tree (metres: its offsets times `unit`), in the
// model's order; InputError naming `what` when a joint is missing.
std::vector<Eigen::Vector3d> smpl_rest_of_motion(const Motion& motion, SmplModel model, double unit,
                                                 const std::string& what);

// The take as arrays of its layout: BEAT2's (`poses`, `trans`, `betas`, `expressions` zero,
// `model`, `gender` "neutral", `mocap_frame_rate`) or Seamless' (`smplh:*`).
std::map<std::string, NpyArray> smpl_take_arrays(const SmplTake& take);

// Axis-angle (radians) to a rotation and back (the angle in [0, pi]).
Eigen::Quaterniond axis_angle_to_quaternion(const Eigen::Vector3d& v);
Eigen::Vector3d quaternion_to_axis_angle(const Eigen::Quaterniond& q);

}  // namespace sa
