#include "app/bvh_info.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/cli_args.h"
#include "data/motion/bvh.h"
#include "data/motion/mirror.h"
#include "data/motion/motion.h"

namespace sa::app {

int bvh_info(const Words& words) {
  Args args(words, {}, {"FILE"}, "bvh info");
  if (args.print_help("Prints a BVH file's structure as JSON.\n")) return 0;
  Bvh bvh = read_bvh(args.positionals()[0]);
  nlohmann::ordered_json j;
  j["joints"] = bvh.joints.size();
  j["joint_names"] = nlohmann::ordered_json::array();
  j["channels_per_joint"] = nlohmann::ordered_json::array();
  for (const auto& joint : bvh.joints) {
    j["joint_names"].push_back(joint.name);
    nlohmann::ordered_json ch = nlohmann::ordered_json::array();
    for (BvhChannel c : joint.channels) ch.push_back(bvh_channel_name(c));
    j["channels_per_joint"].push_back(ch);
  }
  j["frames"] = bvh.frames;
  j["frame_time"] = bvh.frame_time;
  j["fps"] = bvh.fps();
  j["duration_s"] = bvh.frames / bvh.fps();
  j["channels"] = bvh.channel_count;
  j["rotation_order"] = euler_order_name(bvh_rotation_order(bvh));
  const Skeleton skeleton = bvh_skeleton(bvh);               // a pass over the frames, no rotations
  j["translated_joints"] = nlohmann::ordered_json::array();  // moving position channels
  for (int k : skeleton.translated) j["translated_joints"].push_back(skeleton.names[k]);
  auto pairs = find_mirror_pairs(skeleton);
  j["mirror_pairs"] = nlohmann::ordered_json::array();
  for (auto [l, r] : pairs) j["mirror_pairs"].push_back({skeleton.names[l], skeleton.names[r]});
  j["unpaired_sided_joints"] = nlohmann::ordered_json::array();
  for (int k : unpaired_sided_joints(skeleton, pairs)) {
    j["unpaired_sided_joints"].push_back(skeleton.names[k]);
    std::fprintf(stderr, "warning: %s: joint '%s' looks sided but has no partner by name\n",
                 args.positionals()[0].c_str(), skeleton.names[k].c_str());
  }
  std::puts(j.dump(2).c_str());
  return 0;
}

}  // namespace sa::app
