// glTF 2.0 binary (.glb) of one or more people's motion, written with tinygltf (Debian's
// libtinygltf-dev): each skeleton a node hierarchy under a node named for its person (the
// joints' names kept, an end site as a child node "<joint>_end"), one animation with every
// joint's rotation, the root's translation and any moving translation, at the frame times; the
// people at their places in one scene. Blender, Unity, Unreal and three.js's GLTFLoader read it.
// Each person's node has extras {"head": the head joint's name, "forward": [x, y, z] the head's
// facing in its own frame: the person's head_axis where given, else the body's forward at rest}:
// the head's world rotation times `forward`, made horizontal, is its facing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

struct GltfPerson {
  std::string name;  // the person's node, e.g. "person_a"
  Motion motion;
  // The head's facing in its own frame (the generator's, data/motion/head_axis.h); unset: the
  // body's rest forward.
  std::optional<Eigen::Vector3d> head_axis;
};

// Writes `path` atomically. `scale` turns the motion's unit into metres (glTF's), e.g. 0.01 for
// centimetres.
void write_glb(const std::string& path, const std::vector<GltfPerson>& people, double scale = 1.0);

}  // namespace sa
