// Small synthetic skeletons and motions for the data tests.
#pragma once

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "data/motion/bvh.h"
#include "data/motion/motion.h"

namespace sa::test {

// An 11-joint humanoid (cm, Y up, facing +Z, left = +X) as BVH text: root with 6 channels in
// `root_order` rotation order, every other joint with 3 rotation channels in `order`, smooth
// motion over `frames` frames at `fps`, a walk forward along +Z.
inline std::string make_bvh_text(const std::string& order, int frames, double fps,
                                 const std::string& root_order = "",
                                 const std::string& newline = "\n") {
  std::string ro = root_order.empty() ? order : root_order;
  auto rot = [](const std::string& o) {
    std::string s;
    for (char c : o) s += fmt::format(" {}rotation", c);
    return s;
  };
  const std::string nl = newline;
  std::string t = "HIERARCHY" + nl + "ROOT Hips" + nl + "{" + nl + "\tOFFSET 0 90 0" + nl +
                  "\tCHANNELS 6 Xposition Yposition Zposition" + rot(ro) + nl;
  auto joint = [&](const std::string& name, const std::string& off, const std::string& inner) {
    return "JOINT " + name + nl + "{" + nl + "OFFSET " + off + nl + "CHANNELS 3" + rot(order) + nl +
           inner + "}" + nl;
  };
  auto end = [&](const std::string& off) {
    return "End Site" + nl + "{" + nl + "OFFSET " + off + nl + "}" + nl;
  };
  t += joint("Spine", "0 10 0",
             joint("Head", "0 40 0", end("0 15 0")) +
                 joint("LeftArm", "18 35 0", joint("LeftHand", "25 0 0", end("8 0 0"))) +
                 joint("RightArm", "-18 35 0", joint("RightHand", "-25 0 0", end("-8 0 0"))));
  t += joint("LeftUpLeg", "9 -5 0", joint("LeftFoot", "0 -80 2", end("0 -5 10")));
  t += joint("RightUpLeg", "-9 -5 0", joint("RightFoot", "0 -80 2", end("0 -5 10")));
  t += "}" + nl;
  t += fmt::format("MOTION{}Frames: {}{}Frame Time: {:.10f}{}", nl, frames, nl, 1.0 / fps, nl);
  for (int f = 0; f < frames; ++f) {
    double s = f / fps;
    // Absolute root positions (Blender's reading: the channels replace the OFFSET).
    t += fmt::format("{:.5f} {:.5f} {:.5f}", 3 * std::sin(s), 90 + 2 * std::cos(2 * s), 40 * s);
    for (int j = 0; j < 11; ++j) {
      for (int k = 0; k < 3; ++k) {
        double a = 25 * std::sin(1.3 * s + 0.7 * j + 1.9 * k) + (j == 0 && k == 1 ? 30 : 0);
        t += fmt::format(" {:.5f}", a);
      }
    }
    t += nl;
  }
  return t;
}

inline Motion make_motion(const std::string& order = "ZXY", int frames = 60, double fps = 30) {
  return bvh_to_motion(parse_bvh(make_bvh_text(order, frames, fps)));
}

// A skeleton shaped like Talking With Hands / GENEA 2023 captures (cm, Y up, facing +Z,
// left = +X), every joint with 6 channels: `body_world` only translates, horizontally; its child
// `b_root` carries the height (its Y channel) and the body's rotation, turning about Y; the
// spine joint `b_spine0` has a translation that moves; every other joint's position channels
// repeat its OFFSET. Names b_l_* / b_r_*.
struct TwhJoint {
  const char* name;
  int parent;
  double x, y, z;
  double end_x = 0, end_y = 0, end_z = 0;
  bool end = false;
};
inline const std::vector<TwhJoint>& twh_like_joints() {
  static const std::vector<TwhJoint> joints = {
      {"body_world", -1, 0, 0, 0},
      {"b_root", 0, 0, 95, 0},
      {"b_spine0", 1, 0, 8, 0},
      {"b_spine1", 2, 0, 12, 0},
      {"b_neck0", 3, 0, 25, 0},
      {"b_head", 4, 0, 10, 0, 0, 15, 0, true},
      {"b_l_eye", 5, 3, 6, 8, 0, 0, 2, true},
      {"b_r_eye", 5, -3, 6, 8, 0, 0, 2, true},
      {"b_l_shoulder", 3, 4, 22, 0},
      {"b_l_arm", 8, 14, 0, 0},
      {"b_l_forearm", 9, 28, 0, 0},
      {"b_l_wrist", 10, 25, 0, 0, 8, 0, 0, true},
      {"b_r_shoulder", 3, -4, 22, 0},
      {"b_r_arm", 12, -14, 0, 0},
      {"b_r_forearm", 13, -28, 0, 0},
      {"b_r_wrist", 14, -25, 0, 0, -8, 0, 0, true},
      {"b_l_upleg", 1, 9, -5, 0},
      {"b_l_leg", 16, 0, -42, 0},
      {"b_l_foot", 17, 0, -42, 0},
      {"b_l_toe", 18, 0, -6, 12, 0, 0, 5, true},
      {"b_r_upleg", 1, -9, -5, 0},
      {"b_r_leg", 20, 0, -42, 0},
      {"b_r_foot", 21, 0, -42, 0},
      {"b_r_toe", 22, 0, -6, 12, 0, 0, 5, true},
  };
  return joints;
}

// `capture_noise`: as a real Talking With Hands capture, body_world's Zrotation jitters by
// 0.0023° (std) and b_spine1's position channels by up to 0.5 mm, neither of them motion.
inline std::string make_twh_like_bvh_text(int frames, double fps, double phase = 0,
                                          bool capture_noise = false) {
  const auto& joints = twh_like_joints();
  const int J = static_cast<int>(joints.size());
  std::string t = "HIERARCHY\n";
  std::function<void(int, int)> write = [&](int j, int depth) {
    const std::string pad(depth, '\t');
    const TwhJoint& b = joints[j];
    t += pad + (b.parent < 0 ? "ROOT " : "JOINT ") + b.name + "\n" + pad + "{\n";
    t += fmt::format("{}\tOFFSET {:.6f} {:.6f} {:.6f}\n", pad, b.x, b.y, b.z);
    t += pad + "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    for (int c = 0; c < J; ++c) {
      if (joints[c].parent == j) write(c, depth + 1);
    }
    if (b.end) {
      t += fmt::format("{}\tEnd Site\n{}\t{{\n{}\t\tOFFSET {:.6f} {:.6f} {:.6f}\n{}\t}}\n", pad,
                       pad, pad, b.end_x, b.end_y, b.end_z, pad);
    }
    t += pad + "}\n";
  };
  write(0, 0);
  t += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.10f}\n", frames, 1.0 / fps);
  for (int f = 0; f < frames; ++f) {
    const double s = f / fps + phase;
    std::string line;
    for (int j = 0; j < J; ++j) {
      const TwhJoint& b = joints[j];
      double p[3] = {b.x, b.y, b.z}, r[3] = {0, 0, 0};  // r: Z, X, Y degrees
      if (j == 0) {
        p[0] = 20 * std::sin(0.5 * s), p[2] = 30 * s;
        if (capture_noise) r[0] = 0.0023 * std::sqrt(2.0) * std::sin(2.399 * f + 0.3);
      } else if (j == 1) {
        p[1] = 95 + 3 * std::sin(1.1 * s);
        r[0] = 5 * std::sin(0.9 * s), r[1] = 4 * std::sin(1.2 * s), r[2] = 40 * std::sin(0.35 * s);
      } else {
        if (j == 2) {
          p[0] += 0.6 * std::sin(1.7 * s), p[1] += 0.8 * std::sin(2.3 * s);
          p[2] += 0.4 * std::cos(1.3 * s);
        }
        if (j == 3 && capture_noise) p[1] += 0.05 * std::sin(3.7 * f);
        for (int k = 0; k < 3; ++k) r[k] = 20 * std::sin(1.3 * s + 0.7 * j + 1.9 * k);
      }
      line += fmt::format("{}{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f}", j ? " " : "", p[0], p[1],
                          p[2], r[0], r[1], r[2]);
    }
    t += line + "\n";
  }
  return t;
}

// World joint positions [frames, J] of a parsed file, computed from its channels alone (an
// independent check of data/motion/motion.h): each position channel replaces that axis of the
// joint's OFFSET, the rotation channels multiply in the order listed.
inline std::vector<Eigen::Vector3d> bvh_world_positions(const Bvh& bvh) {
  const size_t J = bvh.joints.size();
  std::vector<Eigen::Vector3d> out(bvh.frames * J);
  std::vector<Eigen::Affine3d> world(J);
  for (int f = 0; f < bvh.frames; ++f) {
    const double* v = bvh.frame(f);
    for (size_t j = 0; j < J; ++j) {
      const BvhJoint& b = bvh.joints[j];
      Eigen::Vector3d t = b.offset;
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      for (size_t c = 0; c < b.channels.size(); ++c) {
        const int kind = static_cast<int>(b.channels[c]);
        const double value = v[b.first_channel + c];
        if (kind < 3)
          t[kind] = value;
        else
          r = r * Eigen::AngleAxisd(value * M_PI / 180, Eigen::Vector3d::Unit(kind - 3)).matrix();
      }
      Eigen::Affine3d local = Eigen::Translation3d(t) * Eigen::Affine3d(r);
      world[j] = b.parent < 0 ? local : world[b.parent] * local;
      out[f * J + j] = world[j].translation();
    }
  }
  return out;
}

// The largest distance between corresponding world joint positions of two motions.
inline double max_position_error(const Motion& a, const Motion& b) {
  auto pa = world_positions(a), pb = world_positions(b);
  double worst = pa.size() == pb.size() ? 0.0 : 1e30;
  for (size_t i = 0; i < pa.size() && i < pb.size(); ++i)
    worst = std::max(worst, (pa[i] - pb[i]).norm());
  return worst;
}

// The largest distance between the same joint of two BVH files on the same frame, in their
// unit (infinity when their joints or frames differ in number).
inline double max_joint_distance(const std::string& a, const std::string& b) {
  const auto pa = world_positions(bvh_to_motion(read_bvh(a)));
  const auto pb = world_positions(bvh_to_motion(read_bvh(b)));
  if (pa.size() != pb.size()) return INFINITY;
  double worst = 0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  return worst;
}

}  // namespace sa::test
