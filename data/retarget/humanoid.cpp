#include "data/retarget/humanoid.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/errors.h"
#include "data/motion/joint_names.h"

namespace sa {
namespace {

const char* kSides[] = {"left_", "right_"};
const char* kLimbs[] = {"shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot", "toe"};
const char* kFingers[] = {"thumb", "index", "middle", "ring", "pinky"};

bool has(const std::vector<std::string>& words, const char* w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}
bool has_any(const std::vector<std::string>& words, std::initializer_list<const char*> ws) {
  for (const char* w : ws)
    if (has(words, w)) return true;
  return false;
}

struct Reading {
  std::string bone;  // without its side; a finger's name without its order
  int side = 0;      // +1 left, -1 right
  bool finger = false;
};

// What a joint name says it is, by its words; an empty bone when it says nothing usable (helper
// bones: twist, roll, end sites, IK targets, eyes, jaw).
Reading read_name(const std::string& name) {
  const std::vector<std::string> w = name_words(name);
  Reading r;
  for (const std::string& word : w)
    if (const int s = side_of_word(word); s != 0) r.side = s;
  if (has_any(w, {"twist", "roll", "end", "nub", "top", "site", "eye", "jaw", "tongue", "ik",
                  "pole", "target", "helper", "meta", "metacarpal"}))
    return {};
  auto pick = [&](const char* bone) {
    r.bone = bone;
    return r;
  };
  if (has_any(w, {"thumb"})) return r.finger = true, pick("thumb");
  if (has_any(w, {"index"})) return r.finger = true, pick("index");
  if (has_any(w, {"middle"})) return r.finger = true, pick("middle");
  if (has_any(w, {"ring"})) return r.finger = true, pick("ring");
  if (has_any(w, {"pinky", "pinkie", "little"})) return r.finger = true, pick("pinky");
  if (has_any(w, {"toe", "toes", "toebase", "ball"})) return pick("toe");
  if (has_any(w, {"foot", "ankle"})) return pick("foot");
  const bool arm = has(w, "arm");
  if (has_any(w, {"forearm", "lowerarm", "elbow"}) || (arm && has_any(w, {"fore", "lower"})))
    return pick("forearm");
  if (has_any(w, {"upperarm", "uparm"}) || arm) return pick("upper_arm");
  if (has_any(w, {"clavicle", "collar", "clav", "shoulder"})) return pick("shoulder");
  if (has_any(w, {"hand", "wrist", "palm"})) return pick("hand");
  const bool leg = has(w, "leg");
  if (has_any(w, {"thigh", "upleg", "upperleg"}) || (leg && has_any(w, {"up", "upper"})))
    return pick("thigh");
  if (has_any(w, {"calf", "shin", "knee", "lowerleg"}) || leg) return pick("shin");
  if (has(w, "neck")) return pick("neck");
  if (has(w, "head")) return pick("head");
  if (r.side == 0 && has_any(w, {"hips", "hip", "pelvis"})) return pick("hips");
  if (has_any(w, {"spine", "chest", "upperchest", "torso", "abdomen", "back", "waist", "belly"}))
    return pick("spine");
  return {};
}

int depth_of(const Skeleton& s, int j) {
  int d = 0;
  for (; s.parents[j] >= 0; j = s.parents[j]) ++d;
  return d;
}

// The root-most joint of each canonical bone; a finger's joints in order along its chain.
std::map<std::string, int> bones_by_name(const Skeleton& s) {
  std::map<std::string, int> out;
  std::map<std::string, std::vector<int>> fingers;
  for (int j = 0; j < s.size(); ++j) {
    const Reading r = read_name(s.names[j]);
    if (r.bone.empty()) continue;
    const bool sided =
        r.bone != "hips" && r.bone != "neck" && r.bone != "head" && r.bone != "spine";
    if (sided && r.side == 0) continue;
    if (!sided && r.side != 0) continue;
    const std::string key = (sided ? std::string(r.side > 0 ? "left_" : "right_") : "") + r.bone;
    if (r.finger) {
      fingers[key].push_back(j);
      continue;
    }
    auto it = out.find(key);
    if (it == out.end() || depth_of(s, j) < depth_of(s, it->second)) out[key] = j;
  }
  for (auto& [key, joints] : fingers) {
    std::stable_sort(joints.begin(), joints.end(),
                     [&](int a, int b) { return depth_of(s, a) < depth_of(s, b); });
    for (size_t k = 0; k < joints.size() && k < 3; ++k)
      out[key + std::to_string(k + 1)] = joints[k];
  }
  return out;
}

int common_ancestor(const Skeleton& s, int a, int b) {
  for (int x = a; x >= 0; x = s.parents[x])
    if (descends_from(s, b, x)) return x;
  return -1;
}

// Each bone that should hang below another (a forearm below its upper arm) and does not is
// dropped, from the root outwards.
void drop_misplaced(const Skeleton& s, std::map<std::string, int>& bones) {
  std::vector<std::pair<std::string, std::string>> below;  // (bone, the bone it hangs below)
  for (const char* side : kSides) {
    const std::string p = side;
    below.push_back({p + "shoulder", "hips"});
    below.push_back({p + "upper_arm", p + "shoulder"});
    below.push_back({p + "forearm", p + "upper_arm"});
    below.push_back({p + "hand", p + "forearm"});
    below.push_back({p + "thigh", "hips"});
    below.push_back({p + "shin", p + "thigh"});
    below.push_back({p + "foot", p + "shin"});
    below.push_back({p + "toe", p + "foot"});
    for (const char* f : kFingers) {
      below.push_back({p + f + "1", p + "hand"});
      below.push_back({p + f + "2", p + f + "1"});
      below.push_back({p + f + "3", p + f + "2"});
    }
  }
  below.push_back({"head", "hips"});
  for (const auto& [bone, above] : below) {
    auto b = bones.find(bone);
    if (b == bones.end()) continue;
    auto a = bones.find(above);
    // Without a shoulder, the upper arm hangs below the hips.
    const int anchor = a != bones.end() ? a->second
                       : bone.find("upper_arm") != std::string::npos && bones.count("hips")
                           ? bones.at("hips")
                           : -1;
    if (anchor < 0 || !descends_from(s, b->second, anchor) || b->second == anchor) bones.erase(b);
  }
}

}  // namespace

const std::vector<std::string>& humanoid_bones() {
  static const std::vector<std::string> bones = [] {
    std::vector<std::string> b = {"hips", "head"};
    for (const char* side : kSides) {
      for (const char* limb : kLimbs) b.push_back(std::string(side) + limb);
      for (const char* f : kFingers)
        for (int k = 1; k <= 3; ++k) b.push_back(std::string(side) + f + std::to_string(k));
    }
    return b;
  }();
  return bones;
}

bool descends_from(const Skeleton& s, int joint, int ancestor) {
  for (int j = joint; j >= 0; j = s.parents[j])
    if (j == ancestor) return true;
  return false;
}

Humanoid find_humanoid(const Skeleton& s, const std::string& file,
                       const std::map<std::string, std::string>& overrides) {
  std::map<std::string, int> bones = bones_by_name(s);
  bones.erase("spine");
  const int neck_by_name = bones.count("neck") ? bones.at("neck") : -1;
  bones.erase("neck");
  const auto& known = humanoid_bones();
  for (const auto& [bone, joint] : overrides) {
    if (std::find(known.begin(), known.end(), bone) == known.end())
      throw InputError(
          fmt::format("{}: the map names no bone '{}' (bones: hips, head, "
                      "left_upper_arm, ... as `retarget --print-map` lists them)",
                      file, bone));
    if (joint.empty()) {
      bones.erase(bone);
      continue;
    }
    const int j = s.find(joint);
    if (j < 0)
      throw InputError(
          fmt::format("{}: the map's {}: '{}' is not a joint of it", file, bone, joint));
    bones[bone] = j;
  }
  // Without a joint named as the hips: where the head and the legs meet (Talking With Hands'
  // b_root under body_world), else the root.
  if (!bones.count("hips")) {
    int hips = 0;
    if (bones.count("head") && bones.count("left_thigh"))
      hips = std::max(0, common_ancestor(s, bones.at("head"), bones.at("left_thigh")));
    bones["hips"] = hips;
  }
  drop_misplaced(s, bones);
  std::vector<std::string> missing;
  for (const char* b : {"hips", "head", "left_upper_arm", "right_upper_arm"})
    if (!bones.count(b)) missing.push_back(b);
  if (!missing.empty())
    throw InputError(
        fmt::format("{}: no humanoid found: no {} among its {} joints (name them in --map, e.g. "
                    "'left_upper_arm: MyLeftArm')",
                    file, fmt::join(missing, ", "), s.size()));
  Humanoid h;
  h.bones = bones;
  // The chains on the path from the head up to the hips.
  std::vector<int> path;
  for (int j = s.parents[bones.at("head")]; j >= 0 && j != bones.at("hips"); j = s.parents[j])
    path.push_back(j);
  std::reverse(path.begin(), path.end());
  auto neck_at = std::find(path.begin(), path.end(), neck_by_name);
  h.spine.assign(path.begin(), neck_at);
  h.neck.assign(neck_at, path.end());
  return h;
}

}  // namespace sa
