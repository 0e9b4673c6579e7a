#include "data/motion/joint_sets.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/errors.h"
#include "data/motion/mirror.h"

namespace sa {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_any(const std::string& name, std::initializer_list<const char*> words) {
  std::string n = lower(name);
  for (const char* w : words)
    if (n.find(w) != std::string::npos) return true;
  return false;
}

}  // namespace

int head_joint(const Skeleton& s) {
  for (int j = 0; j < s.size(); ++j)
    if (has_any(s.names[j], {"head"}) && !has_any(s.names[j], {"end", "top"})) return j;
  auto rest = rest_positions(s);
  return static_cast<int>(
      std::max_element(rest.begin(), rest.end(),
                       [](const auto& a, const auto& b) { return a.y() < b.y(); }) -
      rest.begin());
}

JointSets joint_sets(const Skeleton& s, const std::map<std::string, std::string>& extra) {
  JointSets js;
  auto rest = rest_positions(s);
  js.head = head_joint(s);
  auto pairs = find_mirror_pairs(s, extra);
  auto pick = [&](std::initializer_list<const char*> want, int* out) {
    for (auto [l, r] : pairs) {
      if (has_any(s.names[l], want) &&
          !has_any(s.names[l], {"thumb", "index", "middle", "ring", "pinky", "finger"})) {
        out[0] = l, out[1] = r;
        return true;
      }
    }
    return false;
  };
  std::string names;
  for (const auto& n : s.names) names += (names.empty() ? "" : ", ") + n;
  if (!pick({"hand", "wrist"}, js.hand))
    throw InputError(fmt::format("evaluation: no left/right hand joints among: {}", names));
  if (!pick({"foot", "ankle"}, js.foot) && !pick({"toe"}, js.foot))
    throw InputError(fmt::format("evaluation: no left/right foot joints among: {}", names));
  for (int j = 1; j < s.size(); ++j) {
    if (rest[j].y() > rest[0].y() + 0.05) js.upper.push_back(j);
  }
  return js;
}

}  // namespace sa
