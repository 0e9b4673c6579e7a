#include "data/motion/head_axis.h"

#include <Eigen/Geometry>

#include "data/motion/joint_names.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/motion/rotations.h"

namespace sa {

std::vector<int> head_chain(const Skeleton& s, int head) {
  std::vector<int> chain;
  for (int j = head; j > 0; j = s.parents[j]) chain.insert(chain.begin(), j);
  return chain;
}

std::vector<bool> neck_joints(const Skeleton& s, const std::vector<int>& chain) {
  const int n = static_cast<int>(chain.size());
  std::vector<bool> neck(n, false);
  bool named = false;
  for (int i = 0; i + 1 < n; ++i) {
    for (const std::string& w : name_words(s.names[chain[i]]))
      if (w == "neck") neck[i] = named = true;
  }
  if (!named && n >= 3) neck[n - 2] = true;
  return neck;
}

Eigen::Vector3d neutral_head_axis(const Skeleton& skeleton, int head,
                                  const std::vector<float>& mean,
                                  const Eigen::Vector3d& forward_local) {
  if (head <= 0 || head >= skeleton.size() || mean.size() < size_t(3 * skeleton.size()))
    return forward_local.normalized();
  Eigen::Matrix3d chain = Eigen::Matrix3d::Identity();  // the head's rotation relative to the root
  for (int j : head_chain(skeleton, head))
    chain =
        chain * expmap_to_matrix(Eigen::Vector3d(mean[3 * j], mean[3 * j + 1], mean[3 * j + 2]));
  return (chain.transpose() * forward_local).normalized();
}

Eigen::Vector3d drawn_head_axis(const Skeleton& skeleton,
                                const std::optional<Eigen::Vector3d>& given) {
  return given ? given->normalized() : skeleton_forward(skeleton, find_mirror_pairs(skeleton));
}

}  // namespace sa
