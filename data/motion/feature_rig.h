// The rig that features are computed on, for skeletons whose top joints are not the body:
// `data.root_joint` picks the features' root (Talking With Hands: `body_world` carries only
// the horizontal travel, its child `b_root` the height and the body's rotation). The joints
// above the chosen root are folded into its world transform; the features' skeleton is the
// root's subtree. Joints below the root whose translation moves anywhere in the data keep it
// as feature columns (data/motion/features.h). Unfolding gives the source hierarchy back, with the
// horizontal travel on the file's root and the height and rotation on the chosen root.
#pragma once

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

// What varies over a set of motions of one skeleton, accumulated motion by motion.
struct RigSurvey {
  std::vector<bool> rotation_moves;     // [J]
  std::vector<bool> translation_moves;  // [J] (the root: its position)
  void add(const Motion& motion);
};

// The rig for `root_joint` ("auto" = the topmost joint whose rotation varies over the survey,
// descending only through joints with one child; or a joint name). Throws InputError naming
// `key` when the name is not a joint or when joints lie outside the chosen root's subtree
// other than its ancestors.
FeatureRig make_feature_rig(const Skeleton& source, const RigSurvey& survey,
                            const std::string& root_joint, const std::string& key);

// The rig with `root` as the features' root and the source joints `translated` as columns.
FeatureRig rig_with_root(const Skeleton& source, int root, const std::vector<int>& translated);

// A source motion on the rig's skeleton: the chosen root's world transform becomes the root,
// translations of the rig's translated joints per frame (constant ones stay offsets).
Motion fold_motion(const Motion& source, const FeatureRig& rig);

// The inverse: a motion on the rig's skeleton written on the source hierarchy.
Motion unfold_motion(const Motion& features_motion, const FeatureRig& rig);

}  // namespace sa
