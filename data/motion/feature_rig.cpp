#include "data/motion/feature_rig.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace sa {
namespace {

std::vector<int> children_of(const Skeleton& s, int j) {
  std::vector<int> out;
  for (int c = 0; c < s.size(); ++c) {
    if (s.parents[c] == j) out.push_back(c);
  }
  return out;
}

// The chosen root's ancestors, top first.
std::vector<int> ancestors(const Skeleton& s, int root) {
  std::vector<int> out;
  for (int p = s.parents[root]; p >= 0; p = s.parents[p]) out.push_back(p);
  std::reverse(out.begin(), out.end());
  return out;
}

FeatureRig build(const Skeleton& source, int root, const std::vector<bool>& translation_moves,
                 const std::string& key) {
  FeatureRig rig;
  rig.source = source;
  rig.root = root;
  const int J = source.size();
  std::vector<bool> inside(J, false);
  for (int j = 0; j < J; ++j) {
    inside[j] = j == root || (source.parents[j] >= 0 && inside[source.parents[j]]);
  }
  const std::vector<int> above = ancestors(source, root);
  for (int j = 0; j < J; ++j) {
    if (!inside[j] && std::find(above.begin(), above.end(), j) == above.end()) {
      throw InputError(fmt::format(
          "{}: '{}' leaves joint '{}' outside its subtree (only the joints above the features' "
          "root may be folded into it)",
          key, source.names[root], source.names[j]));
    }
  }
  std::vector<int> index(J, -1);
  const std::vector<Eigen::Vector3d> rest = rest_positions(source);
  for (int j = 0; j < J; ++j) {
    if (!inside[j]) continue;
    index[j] = static_cast<int>(rig.joints.size());
    rig.joints.push_back(j);
    rig.skeleton.names.push_back(source.names[j]);
    rig.skeleton.parents.push_back(j == root ? -1 : index[source.parents[j]]);
    rig.skeleton.offsets.push_back(j == root ? rest[j] : source.offsets[j]);
    rig.skeleton.end_sites.push_back(source.end_sites[j]);
    rig.skeleton.position_channels.push_back(j == root || source.has_position_channels(j));
    if (j != root && translation_moves[j]) rig.skeleton.translated.push_back(index[j]);
  }
  return rig;
}

}  // namespace

void RigSurvey::add(const Motion& m) {
  const int J = m.joints();
  if (rotation_range_deg.empty()) {
    rotation_range_deg.assign(J, 0.0), translation_range_m.assign(J, 0.0);
    translation_sum.assign(J, Eigen::Vector3d::Zero()), translation_frames.assign(J, 0.0);
  }
  for (int j = 0; j < J; ++j) {
    double most = 0;
    for (int f = 1; f < m.frames; ++f)
      most = std::max(most, m.rot(f, j).angularDistance(m.rot(0, j)));
    rotation_range_deg[j] = std::max(rotation_range_deg[j], most * 180.0 / M_PI);
  }
  for (int f = 1; f < m.frames; ++f)
    translation_range_m[0] =
        std::max(translation_range_m[0], (m.root_positions[f] - m.root_positions[0]).norm());
  for (int k = 0; k < m.translated_count(); ++k) {
    const int j = m.skeleton.translated[k];
    for (int f = 0; f < m.frames; ++f) {
      translation_range_m[j] =
          std::max(translation_range_m[j], (m.translation(f, k) - m.translation(0, k)).norm());
      translation_sum[j] += m.translation(f, k);
    }
    translation_frames[j] += m.frames;
  }
}

std::optional<Eigen::Vector3d> RigSurvey::mean_translation(int j) const {
  if (j >= int(translation_frames.size()) || translation_frames[j] <= 0 || translates(j))
    return std::nullopt;
  return Eigen::Vector3d(translation_sum[j] / translation_frames[j]);
}

FeatureRig make_feature_rig(const Skeleton& source, const RigSurvey& survey,
                            const std::string& root_joint, const std::string& key,
                            std::string* why) {
  const int J = source.size();
  std::vector<bool> trans(J, false);
  for (int j = 0; j < J; ++j) trans[j] = survey.translates(j);
  auto turns = [&](int j) { return survey.rotation_range_deg.empty() || survey.turns(j); };
  int root = 0;
  if (root_joint == "auto") {
    std::string passed;
    while (!turns(root)) {
      const std::vector<int> kids = children_of(source, root);
      if (kids.size() != 1) break;
      passed += fmt::format("{}'{}' strays {:.4f}°", passed.empty() ? "" : ", ", source.names[root],
                            survey.rotation_range_deg[root]);
      root = kids[0];
    }
    if (!turns(root)) root = 0;  // nothing turns: keep the file's root
    if (why) {
      *why = turns(root) && !survey.rotation_range_deg.empty()
                 ? fmt::format(
                       "the topmost joint that turns (strays {:.1f}° from its first "
                       "frame's rotation, over the {:.0f}° threshold)",
                       survey.rotation_range_deg[root], RigSurvey::kTurnsDeg)
                 : std::string("no joint turns: the file's root");
      if (!passed.empty()) *why += "; above it, not turning: " + passed;
    }
  } else {
    root = source.find(root_joint);
    if (root < 0) {
      throw InputError(fmt::format("{}: '{}' is not a joint of the skeleton (its root is '{}')",
                                   key, root_joint, source.names.empty() ? "" : source.names[0]));
    }
    if (why) *why = "named by data.root_joint";
  }
  FeatureRig rig = build(source, root, trans, key);
  // A joint whose translation only jitters holds its mean as its offset.
  for (size_t i = 1; i < rig.joints.size(); ++i)
    if (auto mean = survey.mean_translation(rig.joints[i])) rig.skeleton.offsets[i] = *mean;
  return rig;
}

FeatureRig rig_with_root(const Skeleton& source, int root, const std::vector<int>& translated) {
  if (root < 0 || root >= source.size())
    throw InputError(fmt::format("rig: root joint {} outside the skeleton", root));
  std::vector<bool> moves(source.size(), false);
  for (int j : translated) moves.at(j) = true;
  return build(source, root, moves, "rig");
}

Motion fold_motion(const Motion& src, const FeatureRig& rig) {
  Motion out;
  out.skeleton = rig.skeleton;
  out.fps = src.fps;
  out.frames = src.frames;
  const std::vector<int>& translated = rig.skeleton.translated;
  const int F = rig.skeleton.size(), T = static_cast<int>(translated.size());
  const std::vector<int> slot = src.translation_slots();
  for (int k = 0; k < src.translated_count(); ++k) {
    const int j = src.skeleton.translated[k];
    const auto it = std::find(rig.joints.begin(), rig.joints.end(), j);
    const int fj = it == rig.joints.end() ? -1 : static_cast<int>(it - rig.joints.begin());
    if (j != rig.root && fj >= 0 &&
        std::find(translated.begin(), translated.end(), fj) == translated.end()) {
      double range = 0;
      for (int f = 1; f < src.frames; ++f)
        range = std::max(range, (src.translation(f, k) - src.translation(0, k)).norm());
      if (range <= RigSurvey::kTranslatesM) continue;  // jitter: the rig's offset stands for it
      throw InputError(fmt::format(
          "joint '{}' translates in this motion, but the store's features hold no translation "
          "for it (preprocess this data with it)",
          src.skeleton.names[j]));
    }
  }
  out.rotations.resize(static_cast<size_t>(src.frames) * F);
  out.root_positions.resize(src.frames);
  out.translations.resize(static_cast<size_t>(src.frames) * T);
  const std::vector<int> above = ancestors(src.skeleton, rig.root);
  auto local_offset = [&](int f, int j) {
    return slot[j] >= 0 ? src.translation(f, slot[j]) : src.skeleton.offsets[j];
  };
  for (int f = 0; f < src.frames; ++f) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int a : above) {
      p = a == 0 ? src.root_positions[f] : Eigen::Vector3d(p + q * local_offset(f, a));
      q = q * src.rot(f, a);
    }
    const int r = rig.root;
    out.root_positions[f] =
        r == 0 ? src.root_positions[f] : Eigen::Vector3d(p + q * local_offset(f, r));
    out.rot(f, 0) = (q * src.rot(f, r)).normalized();
    for (int i = 1; i < F; ++i) out.rot(f, i) = src.rot(f, rig.joints[i]);
    for (int k = 0; k < T; ++k) out.translation(f, k) = local_offset(f, rig.joints[translated[k]]);
  }
  return out;
}

Motion unfold_motion(const Motion& m, const FeatureRig& rig) {
  const Skeleton& s = rig.source;
  const int J = s.size(), F = rig.skeleton.size();
  Motion out;
  out.skeleton = s;
  // Below the root, the rig's offsets (a jittering translation's mean stands for it).
  for (int i = 1; i < F; ++i) out.skeleton.offsets[rig.joints[i]] = rig.skeleton.offsets[i];
  out.fps = m.fps;
  out.frames = m.frames;
  out.rotations.assign(static_cast<size_t>(m.frames) * J, Eigen::Quaterniond::Identity());
  out.root_positions.resize(m.frames);
  const int r = rig.root;
  // The chosen root takes the height when it may translate, the file's root the rest.
  const bool root_translates = r != 0 && s.has_position_channels(r);
  out.skeleton.translated.clear();
  for (int k : rig.skeleton.translated) out.skeleton.translated.push_back(rig.joints[k]);
  if (root_translates) out.skeleton.translated.push_back(r);
  std::sort(out.skeleton.translated.begin(), out.skeleton.translated.end());
  const std::vector<int> slot = out.translation_slots();
  out.translations.resize(static_cast<size_t>(m.frames) * out.skeleton.translated.size());
  const std::vector<int> mslot = m.translation_slots();
  // With identity rotations above the root, its world position is the file root's position
  // plus the offsets between them.
  Eigen::Vector3d between = Eigen::Vector3d::Zero();
  for (int a : ancestors(s, r)) {
    if (a != 0) between += s.offsets[a];
  }
  for (int f = 0; f < m.frames; ++f) {
    const Eigen::Vector3d p = m.root_positions[f];
    if (r == 0) {
      out.root_positions[f] = p;
    } else if (root_translates) {
      Eigen::Vector3d top = s.offsets[0];
      top.x() = p.x() - between.x() - s.offsets[r].x();
      top.z() = p.z() - between.z() - s.offsets[r].z();
      out.root_positions[f] = top;
      out.translation(f, slot[r]) = p - top - between;
    } else {
      out.root_positions[f] = p - between - s.offsets[r];
    }
    for (int i = 0; i < F; ++i) out.rot(f, rig.joints[i]) = m.rot(f, i);
    for (int i = 1; i < F; ++i) {
      const int j = rig.joints[i];
      if (slot[j] >= 0) out.translation(f, slot[j]) = m.translation(f, mslot[i]);
    }
  }
  return out;
}

}  // namespace sa
