#include "data/motion/motion.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <functional>

#include "core/errors.h"

namespace sa {

int Skeleton::find(const std::string& name) const {
  for (int j = 0; j < size(); ++j) {
    if (names[j] == name) return j;
  }
  return -1;
}

std::vector<int> Motion::translation_slots() const {
  std::vector<int> slot(joints(), -1);
  for (int k = 0; k < translated_count(); ++k) slot[skeleton.translated[k]] = k;
  return slot;
}

namespace {

// Each joint's value index per position axis (-1: no such channel).
std::vector<std::array<int, 3>> position_channels(const Bvh& bvh) {
  std::vector<std::array<int, 3>> pos(bvh.joints.size(), {-1, -1, -1});
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const int kind = static_cast<int>(joint.channels[c]);
      if (kind < 3) pos[j][kind] = joint.first_channel + static_cast<int>(c);
    }
  }
  return pos;
}

}  // namespace

Skeleton bvh_skeleton(const Bvh& bvh) {
  Skeleton sk;
  const int J = static_cast<int>(bvh.joints.size());
  const auto pos_channel = position_channels(bvh);
  sk.position_channels.assign(J, false);
  for (int j = 0; j < J; ++j) {
    const BvhJoint& joint = bvh.joints[j];
    sk.names.push_back(joint.name);
    sk.parents.push_back(joint.parent);
    sk.offsets.push_back(joint.offset);
    sk.end_sites.push_back(joint.end_site);
    sk.position_channels[j] = pos_channel[j] != std::array<int, 3>{-1, -1, -1};
  }
  // Position channels replace their axis of the offset; constant ones become the offset.
  for (int j = 1; j < J; ++j) {
    if (!sk.position_channels[j] || bvh.frames == 0) continue;
    bool moves = false;
    for (int a = 0; a < 3 && !moves; ++a) {
      const int c = pos_channel[j][a];
      if (c < 0) continue;
      const double v0 = bvh.frame(0)[c];
      for (int f = 1; f < bvh.frames && !moves; ++f) moves = bvh.frame(f)[c] != v0;
    }
    if (moves) {
      sk.translated.push_back(j);
    } else {
      for (int a = 0; a < 3; ++a)
        if (pos_channel[j][a] >= 0) sk.offsets[j][a] = bvh.frame(0)[pos_channel[j][a]];
    }
  }
  return sk;
}

Motion bvh_to_motion(const Bvh& bvh) {
  Motion m;
  const int J = static_cast<int>(bvh.joints.size());
  m.skeleton = bvh_skeleton(bvh);
  const auto pos_channel = position_channels(bvh);
  m.fps = bvh.fps();
  m.frames = bvh.frames;
  auto local = [&](int f, int j) {
    Eigen::Vector3d p = bvh.joints[j].offset;
    for (int a = 0; a < 3; ++a) {
      if (pos_channel[j][a] >= 0) p[a] = bvh.frame(f)[pos_channel[j][a]];
    }
    return p;
  };
  const int T = m.translated_count();
  m.rotations.resize(static_cast<size_t>(m.frames) * J);
  m.root_positions.resize(m.frames);
  m.translations.resize(static_cast<size_t>(m.frames) * T);
  constexpr double kDeg = M_PI / 180.0;
  for (int f = 0; f < m.frames; ++f) {
    const double* v = bvh.frame(f);
    for (int j = 0; j < J; ++j) {
      const BvhJoint& joint = bvh.joints[j];
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        int kind = static_cast<int>(joint.channels[c]);
        if (kind >= 3) {
          double value = v[joint.first_channel + c];
          q = q *
              Eigen::Quaterniond(Eigen::AngleAxisd(value * kDeg, Eigen::Vector3d::Unit(kind - 3)));
        }
      }
      m.rot(f, j) = q.normalized();
    }
    if (J > 0) m.root_positions[f] = local(f, 0);
    for (int k = 0; k < T; ++k) m.translation(f, k) = local(f, m.skeleton.translated[k]);
  }
  return m;
}

EulerOrder bvh_rotation_order(const Bvh& bvh) {
  for (const auto& joint : bvh.joints) {
    std::string order;
    for (BvhChannel c : joint.channels) {
      int kind = static_cast<int>(c);
      if (kind >= 3) order.push_back(static_cast<char>('X' + kind - 3));
    }
    if (order.size() == 3) return parse_euler_order(order);
  }
  return parse_euler_order("ZXY");
}

Bvh motion_to_bvh(const Motion& m, const EulerOrder& order, std::vector<Eigen::Vector3d>* angles) {
  Bvh bvh;
  const int J = m.joints();
  const BvhChannel rot[3] = {static_cast<BvhChannel>(3 + order[0]),
                             static_cast<BvhChannel>(3 + order[1]),
                             static_cast<BvhChannel>(3 + order[2])};
  const std::vector<int> slot = m.translation_slots();
  for (int j = 0; j < J; ++j) {
    BvhJoint joint;
    joint.name = m.skeleton.names[j];
    joint.parent = m.skeleton.parents[j];
    joint.offset = m.skeleton.offsets[j];
    joint.end_site = m.skeleton.end_sites[j];
    if (j == 0 || m.skeleton.has_position_channels(j) || slot[j] >= 0)
      joint.channels = {BvhChannel::kXpos, BvhChannel::kYpos, BvhChannel::kZpos};
    joint.channels.insert(joint.channels.end(), rot, rot + 3);
    bvh.joints.push_back(std::move(joint));
  }
  // The channels in the order the hierarchy lists the joints (depth first, children by index,
  // as the writer writes it): a skeleton whose joints are in another order (SMPL's: both hips
  // before either knee) keeps each joint's values under its own name.
  int count = 0;
  std::function<void(int)> assign = [&](int j) {
    bvh.joints[j].first_channel = count;
    count += static_cast<int>(bvh.joints[j].channels.size());
    for (int c = j + 1; c < J; ++c)
      if (bvh.joints[c].parent == j) assign(c);
  };
  if (J > 0) assign(0);
  bvh.channel_count = count;
  bvh.frames = m.frames;
  bvh.frame_time = 1.0 / m.fps;
  bvh.values.resize(static_cast<size_t>(m.frames) * count);
  constexpr double kRad = 180.0 / M_PI;
  // Each joint's angles the nearest to its previous frame's (matrix_to_euler_near): curves
  // without whole-turn wraps or 180-degree flips, as an Euler filter leaves them, for the tools
  // that interpolate the channels themselves. The first frame continues from `angles` where
  // given, else has the principal angles (matrix_to_euler): a motion that never wraps or flips
  // is written as it always was.
  std::vector<Eigen::Vector3d> prev(J, Eigen::Vector3d::Zero());
  std::vector<char> started(J, 0);
  if (angles && angles->size() == static_cast<size_t>(J)) prev = *angles, started.assign(J, 1);
  for (int f = 0; f < m.frames; ++f) {
    double* row = bvh.values.data() + static_cast<size_t>(f) * count;
    for (int j = 0; j < J; ++j) {
      double* v = row + bvh.joints[j].first_channel;
      if (bvh.joints[j].channels.size() == 6) {
        const Eigen::Vector3d& p = j == 0         ? m.root_positions[f]
                                   : slot[j] >= 0 ? m.translation(f, slot[j])
                                                  : m.skeleton.offsets[j];
        *v++ = p.x(), *v++ = p.y(), *v++ = p.z();
      }
      const Eigen::Matrix3d rot = m.rot(f, j).toRotationMatrix();
      const Eigen::Vector3d r =
          started[j] ? matrix_to_euler_near(rot, order, prev[j]) : matrix_to_euler(rot, order);
      if (r.allFinite()) prev[j] = r, started[j] = 1;  // a non-finite frame stays on its frame
      const Eigen::Vector3d e = r * kRad;
      *v++ = e[0], *v++ = e[1], *v++ = e[2];
    }
  }
  if (angles) *angles = prev;
  return bvh;
}

void scale_motion(Motion& m, double factor) {
  for (auto& o : m.skeleton.offsets) o *= factor;
  for (auto& e : m.skeleton.end_sites) {
    if (e) *e *= factor;
  }
  for (auto& p : m.root_positions) p *= factor;
  for (auto& t : m.translations) t *= factor;
}

Motion slice_motion(const Motion& m, int start, int count) {
  if (start < 0 || count < 0 || start + count > m.frames) {
    throw std::out_of_range(
        fmt::format("slice [{}, {}) outside {} frames", start, start + count, m.frames));
  }
  Motion out;
  out.skeleton = m.skeleton;
  out.fps = m.fps;
  out.frames = count;
  const size_t J = m.joints();
  out.rotations.assign(m.rotations.begin() + start * J, m.rotations.begin() + (start + count) * J);
  out.root_positions.assign(m.root_positions.begin() + start,
                            m.root_positions.begin() + start + count);
  const size_t T = m.skeleton.translated.size();
  out.translations.assign(m.translations.begin() + start * T,
                          m.translations.begin() + (start + count) * T);
  return out;
}

std::vector<Eigen::Quaterniond> world_rotations(const Motion& m) {
  const int J = m.joints();
  std::vector<Eigen::Quaterniond> world(m.rotations.size());
  for (int f = 0; f < m.frames; ++f) {
    for (int j = 0; j < J; ++j) {
      int p = m.skeleton.parents[j];
      size_t i = static_cast<size_t>(f) * J + j;
      world[i] = p < 0 ? m.rot(f, j) : world[static_cast<size_t>(f) * J + p] * m.rot(f, j);
    }
  }
  return world;
}

std::vector<Eigen::Vector3d> world_positions(const Motion& m) {
  const int J = m.joints();
  std::vector<Eigen::Quaterniond> world(J);
  std::vector<Eigen::Vector3d> pos(static_cast<size_t>(m.frames) * J);
  const std::vector<int> slot = m.translation_slots();
  for (int f = 0; f < m.frames; ++f) {
    Eigen::Vector3d* p = pos.data() + static_cast<size_t>(f) * J;
    for (int j = 0; j < J; ++j) {
      int parent = m.skeleton.parents[j];
      if (parent < 0) {
        world[j] = m.rot(f, j);
        p[j] = m.root_positions[f];
      } else {
        world[j] = world[parent] * m.rot(f, j);
        p[j] = p[parent] +
               world[parent] * (slot[j] < 0 ? m.skeleton.offsets[j] : m.translation(f, slot[j]));
      }
    }
  }
  return pos;
}

std::vector<Eigen::Vector3d> rest_positions(const Skeleton& s) {
  std::vector<Eigen::Vector3d> p(s.size());
  for (int j = 0; j < s.size(); ++j) {
    p[j] = s.parents[j] < 0 ? s.offsets[j] : p[s.parents[j]] + s.offsets[j];
  }
  return p;
}

}  // namespace sa
