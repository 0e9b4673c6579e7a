// One person's motion as the report's 3D viewer reads it (experiments/viewer/viewer.js): the
// skeleton and, per frame, each joint's local rotation and the moving translations, already
// converted from the BVH's Euler channels (Blender's reading: data/motion/motion.h), so the
// browser draws the first frame without parsing BVH text. Arrays are little-endian and base64
// encoded: rotations int16 (÷ kQuaternionScale), positions float32.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>

#include "data/motion/motion.h"

namespace sa::exp {

// {"fps", "frames", "scale" (1, or 0.01 when the body is over 10 units tall: centimetres),
//  "joints": [{"name", "parent", "offset": [x, y, z], "end": bool}] (End Sites as joints),
//  "head": the head's index in "joints" (data/motion/joint_sets.h head_joint),
//  "forward": [x, y, z] the head's facing in its own frame: `head_axis` where given (the
//             generator's, data/motion/head_axis.h, as the video draws it), else the body's
//             forward at rest (data/motion/motion_ops.h skeleton_forward); the head's world
//             rotation times it, made horizontal, is where the head faces,
//  "rotations": [frames, J, 4] xyzw of the joints that are not End Sites (int16),
//  "root": [frames, 3] the root's position, "translated": [joint indices],
//  "translations": [frames, translated, 3]}
nlohmann::json viewer_motion(const Motion& motion,
                             const std::optional<Eigen::Vector3d>& head_axis = std::nullopt);

// A rotation component c is stored as round(c × kQuaternionScale).
constexpr double kQuaternionScale = 32767;

}  // namespace sa::exp
