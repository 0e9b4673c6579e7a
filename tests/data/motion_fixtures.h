// Small synthetic skeletons and motions for the data tests.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "data/bvh.h"
#include "data/motion.h"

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
    t += fmt::format("{:.5f} {:.5f} {:.5f}", 3 * std::sin(s), 2 * std::cos(2 * s), 40 * s);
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

// The largest distance between corresponding world joint positions of two motions.
inline double max_position_error(const Motion& a, const Motion& b) {
  auto pa = world_positions(a), pb = world_positions(b);
  double worst = pa.size() == pb.size() ? 0.0 : 1e30;
  for (size_t i = 0; i < pa.size() && i < pb.size(); ++i)
    worst = std::max(worst, (pa[i] - pb[i]).norm());
  return worst;
}

}  // namespace sa::test
