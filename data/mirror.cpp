#include "data/mirror.h"

#include <fmt/format.h>

#include <cctype>
#include <cstring>

#include "core/errors.h"

namespace sa {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// The right-side name for a left-side `name` by the naming rules, or "" when none applies.
std::string right_name(const std::string& name) {
  for (auto [l, r] :
       {std::pair{"Left", "Right"}, std::pair{"left", "right"}, std::pair{"LEFT", "RIGHT"}}) {
    if (auto at = name.find(l); at != std::string::npos) {
      return name.substr(0, at) + r + name.substr(at + std::strlen(l));
    }
  }
  if (name.size() > 1 && name[0] == 'L' &&
      (std::isupper(static_cast<unsigned char>(name[1])) || name[1] == '_')) {
    return "R" + name.substr(1);
  }
  if (starts_with(name, "l_")) return "r_" + name.substr(2);
  for (auto [l, r] : {std::pair{"_L", "_R"}, std::pair{"_l", "_r"}, std::pair{".L", ".R"}}) {
    if (ends_with(name, l)) return name.substr(0, name.size() - 2) + r;
  }
  return "";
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
    std::string r = right_name(s.names[j]);
    if (!r.empty()) add(j, s.find(r));
  }
  return pairs;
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
  }
  for (int f = 0; f < m.frames; ++f) {
    for (int j = 0; j < J; ++j) {
      Eigen::Matrix3d r = M * m.rot(f, plan.counterpart[j]).toRotationMatrix() * M;
      out.rot(f, j) = Eigen::Quaterniond(r).normalized();
    }
    out.root_positions[f] = M * m.root_positions[f];
  }
  return out;
}

}  // namespace sa
