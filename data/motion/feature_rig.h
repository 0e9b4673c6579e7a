// The rig that features are computed on, for skeletons whose top joints are not the body:
// `data.root_joint` picks the features' root (Talking With Hands: `body_world` carries only
// the horizontal travel, its child `b_root` the height and the body's rotation). The joints
// above the chosen root are folded into its world transform; the features' skeleton is the
// root's subtree. Joints below the root whose translation moves anywhere in the data keep it
// as feature columns (data/motion/features.h). Unfolding gives the source hierarchy back, with the
// horizontal travel on the file's root and the height and rotation on the chosen root.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

struct FeatureRig {
  Skeleton source;          // the hierarchy as read, position channels included
  int root = 0;             // the features' root, a joint of `source`
  std::vector<int> joints;  // the source joint of each feature joint (root's subtree)
  Skeleton skeleton;        // the features' skeleton: root first (offset: its rest world position),
                            // skeleton.translated = the joints with translation columns

  bool folds() const { return root != 0; }
};

// What varies over a set of motions of one skeleton, accumulated motion by motion. Capture
// noise is not motion: a joint turns when its rotation strays more than kTurnsDeg from its
// first frame's anywhere in the data, and translates when its translation strays more than
// kTranslatesM (Talking With Hands' `body_world` varies by 0.0023° of capture noise; a body
// turns by tens of degrees).
struct RigSurvey {
  static constexpr double kTurnsDeg = 1.0;
  static constexpr double kTranslatesM = 0.002;
  std::vector<double> rotation_range_deg;        // [J] the largest angle from the first frame's
  std::vector<double> translation_range_m;       // [J] likewise for the translation (the root: its
                                                 // position); 0 for a joint with fixed offset
  std::vector<Eigen::Vector3d> translation_sum;  // [J] of the translated joints' values
  std::vector<double> translation_frames;        // [J]
  void add(const Motion& motion);
  bool turns(int j) const {
    return j < int(rotation_range_deg.size()) && rotation_range_deg[j] > kTurnsDeg;
  }
  bool translates(int j) const {
    return j < int(translation_range_m.size()) && translation_range_m[j] > kTranslatesM;
  }
  // The mean translation of a joint whose translation only jitters (its offset in the rig).
  std::optional<Eigen::Vector3d> mean_translation(int j) const;
};

// The rig for `root_joint` ("auto" = the topmost joint that turns over the survey, descending
// only through joints with one child; or a joint name). `why`, when given, receives the
// reason for the choice in words (for the log). Throws InputError naming
// `key` when the name is not a joint or when joints lie outside the chosen root's subtree
// other than its ancestors.
FeatureRig make_feature_rig(const Skeleton& source, const RigSurvey& survey,
                            const std::string& root_joint, const std::string& key,
                            std::string* why = nullptr);

// The rig with `root` as the features' root and the source joints `translated` as columns.
FeatureRig rig_with_root(const Skeleton& source, int root, const std::vector<int>& translated);

// A source motion on the rig's skeleton: the chosen root's world transform becomes the root,
// translations of the rig's translated joints per frame (constant ones stay offsets; one that
// only jitters, within RigSurvey::kTranslatesM, takes the rig's offset). Throws InputError for
// a joint that translates further but has no translation in the rig.
Motion fold_motion(const Motion& source, const FeatureRig& rig);

// The inverse: a motion on the rig's skeleton written on the source hierarchy.
Motion unfold_motion(const Motion& features_motion, const FeatureRig& rig);

}  // namespace sa
