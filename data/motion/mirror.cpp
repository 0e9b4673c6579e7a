#include "data/motion/mirror.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "core/errors.h"
#include "data/motion/joint_names.h"

namespace sa {
namespace {

bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }

// The word for the other side, in the same case pattern ("Left" -> "Right", "l" -> "r").
std::string other_side(const std::string& word) {
  std::string to = side_of_word(word) > 0 ? (word.size() == 1 ? "r" : "right")
                                          : (word.size() == 1 ? "l" : "left");
  const bool all_upper = std::all_of(word.begin(), word.end(), is_upper);
  for (size_t i = 0; i < to.size(); ++i) {
    if (all_upper || (i == 0 && is_upper(word[0])))
      to[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(to[i])));
  }
  return to;
}

// Each reading of `name` with one side word swapped: (its side, the other side's name).
std::vector<std::pair<int, std::string>> swapped_names(const std::string& name) {
  std::vector<std::pair<int, std::string>> out;
  for (const NameWord& t : name_word_spans(name)) {
    const std::string word = name.substr(t.begin, t.size);
    if (const int side = side_of_word(word); side != 0) {
      out.emplace_back(side,
                       name.substr(0, t.begin) + other_side(word) + name.substr(t.begin + t.size));
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> find_mirror_pairs(
    const Skeleton& s, const std::map<std::string, std::string>& extra) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<bool> used(s.size(), false);
  auto add = [&](int l, int r) {
    if (l >= 0 && r >= 0 && l != r && !used[l] && !used[r]) {
      pairs.emplace_back(l, r);
      used[l] = used[r] = true;
    }
  };
  for (const auto& [l, r] : extra) {
    int li = s.find(l), ri = s.find(r);
    if (li < 0 || ri < 0) {
      throw InputError(
          fmt::format("data.mirror_pairs: joint '{}' is not in the skeleton", li < 0 ? l : r));
    }
    add(li, ri);
  }
  for (int j = 0; j < s.size(); ++j) {
    for (const auto& [side, other] : swapped_names(s.names[j])) {
      const int k = s.find(other);
      if (k >= 0) side > 0 ? add(j, k) : add(k, j);
    }
  }
  return pairs;
}

std::vector<int> unpaired_sided_joints(const Skeleton& s,
                                       const std::vector<std::pair<int, int>>& pairs) {
  std::vector<bool> paired(s.size(), false);
  for (auto [l, r] : pairs) paired[l] = paired[r] = true;
  std::vector<int> out;
  for (int j = 0; j < s.size(); ++j) {
    if (!paired[j] && !swapped_names(s.names[j]).empty()) out.push_back(j);
  }
  return out;
}

MirrorPlan plan_mirror(const Skeleton& s, const std::map<std::string, std::string>& extra) {
  MirrorPlan plan;
  plan.pairs = find_mirror_pairs(s, extra);
  if (plan.pairs.empty()) {
    throw InputError(
        "mirror: no left/right joint pairs found by name; list them in "
        "data.mirror_pairs");
  }
  plan.counterpart.resize(s.size());
  for (int j = 0; j < s.size(); ++j) plan.counterpart[j] = j;
  for (auto [l, r] : plan.pairs) plan.counterpart[l] = r, plan.counterpart[r] = l;
  std::vector<Eigen::Vector3d> rest = rest_positions(s);
  Eigen::Vector3d lateral = Eigen::Vector3d::Zero();
  for (auto [l, r] : plan.pairs) lateral += (rest[l] - rest[r]).cwiseAbs();
  lateral.maxCoeff(&plan.axis);
  return plan;
}

Motion mirror_motion(const Motion& m, const MirrorPlan& plan) {
  Motion out = m;
  const int J = m.joints();
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M(plan.axis, plan.axis) = -1;
  for (int j = 0; j < J; ++j) {
    int c = plan.counterpart[j];
    out.skeleton.offsets[j] = M * m.skeleton.offsets[c];
    const auto& end = m.skeleton.end_sites[c];
    out.skeleton.end_sites[j] = end ? std::optional<Eigen::Vector3d>(M * *end) : std::nullopt;
    if (!m.skeleton.position_channels.empty())
      out.skeleton.position_channels[j] = m.skeleton.position_channels[c];
  }
  // Moving translations follow their joint to its counterpart, reflected.
  const std::vector<int> slot = m.translation_slots();
  out.skeleton.translated.clear();
  for (int j = 0; j < J; ++j) {
    if (slot[plan.counterpart[j]] >= 0) out.skeleton.translated.push_back(j);
  }
  const int T = m.translated_count();
  for (int f = 0; f < m.frames; ++f) {
    for (int j = 0; j < J; ++j) {
      Eigen::Matrix3d r = M * m.rot(f, plan.counterpart[j]).toRotationMatrix() * M;
      out.rot(f, j) = Eigen::Quaterniond(r).normalized();
    }
    out.root_positions[f] = M * m.root_positions[f];
    for (int k = 0; k < T; ++k)
      out.translation(f, k) =
          M * m.translation(f, slot[plan.counterpart[out.skeleton.translated[k]]]);
  }
  return out;
}

}  // namespace sa
