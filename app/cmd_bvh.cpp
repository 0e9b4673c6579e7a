// `socialagent bvh info FILE` and `socialagent bvh convert IN OUT [--fps N] [--mirror]`.
#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/errors.h"
#include "data/motion/bvh.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"

namespace sa::app {
namespace {

int bvh_info(const Words& words) {
  Args args(words, {}, {"FILE"}, "bvh info");
  if (args.help())
    return std::fputs(("Prints a BVH file's structure as JSON.\n" + args.usage()).c_str(), stdout),
           0;
  Bvh bvh = read_bvh(args.positionals()[0]);
  nlohmann::ordered_json j;
  j["joints"] = bvh.joints.size();
  j["joint_names"] = nlohmann::ordered_json::array();
  j["channels_per_joint"] = nlohmann::ordered_json::array();
  for (const auto& joint : bvh.joints) {
    j["joint_names"].push_back(joint.name);
    nlohmann::ordered_json ch = nlohmann::ordered_json::array();
    for (BvhChannel c : joint.channels) ch.push_back(bvh_channel_name(c));
    j["channels_per_joint"].push_back(ch);
  }
  j["frames"] = bvh.frames;
  j["frame_time"] = bvh.frame_time;
  j["fps"] = bvh.fps();
  j["duration_s"] = bvh.frames / bvh.fps();
  j["channels"] = bvh.channel_count;
  Motion m = bvh_to_motion(bvh);
  j["translated_joints"] = nlohmann::ordered_json::array();  // moving position channels
  for (int k : m.skeleton.translated) j["translated_joints"].push_back(m.skeleton.names[k]);
  auto pairs = find_mirror_pairs(m.skeleton);
  j["mirror_pairs"] = nlohmann::ordered_json::array();
  for (auto [l, r] : pairs) j["mirror_pairs"].push_back({m.skeleton.names[l], m.skeleton.names[r]});
  j["unpaired_sided_joints"] = nlohmann::ordered_json::array();
  for (int k : unpaired_sided_joints(m.skeleton, pairs)) {
    j["unpaired_sided_joints"].push_back(m.skeleton.names[k]);
    std::fprintf(stderr, "warning: %s: joint '%s' looks sided but has no partner by name\n",
                 args.positionals()[0].c_str(), m.skeleton.names[k].c_str());
  }
  std::puts(j.dump(2).c_str());
  return 0;
}

int bvh_convert(const Words& words) {
  Args args(words,
            {{"fps", true, false, "resample to this frame rate"},
             {"mirror", false, false, "mirror left and right"},
             {"mirror-pair", true, true, "an extra LEFT=RIGHT joint pair for --mirror"},
             {"order", true, false, "rotation channel order to write (default: the input's)"}},
            {"IN", "OUT"}, "bvh convert");
  if (args.help())
    return std::fputs(("Resamples and/or mirrors a BVH file.\n" + args.usage()).c_str(), stdout), 0;
  Bvh bvh = read_bvh(args.positionals()[0]);
  Motion m = bvh_to_motion(bvh);
  if (args.has("fps")) {
    char* end = nullptr;
    const std::string text = args.get("fps");  // strtod's `end` points into it
    double fps = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(fps > 0) || fps > 1000) {
      throw UsageError(fmt::format("bvh convert: --fps: expected a rate in (0, 1000], got '{}'",
                                   args.get("fps")));
    }
    m = resample(m, fps);
  }
  if (args.has("mirror")) {
    std::map<std::string, std::string> extra;
    for (const auto& p : args.all("mirror-pair")) {
      auto eq = p.find('=');
      if (eq == std::string::npos)
        throw UsageError("bvh convert: --mirror-pair: expected LEFT=RIGHT, got '" + p + "'");
      extra[p.substr(0, eq)] = p.substr(eq + 1);
    }
    m = mirror_motion(m, plan_mirror(m.skeleton, extra));
  }
  EulerOrder order = bvh_rotation_order(bvh);
  if (args.has("order")) {
    try {
      order = parse_euler_order(args.get("order"));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("bvh convert: --order: ") + e.what());
    }
  }
  write_bvh(args.positionals()[1], motion_to_bvh(m, order));
  std::fprintf(stderr, "wrote %s: %d frames at %g fps\n", args.positionals()[1].c_str(), m.frames,
               m.fps);
  return 0;
}

}  // namespace

int cmd_bvh(const Words& words) {
  const std::string usage =
      "usage: socialagent bvh info FILE | bvh convert IN OUT [--fps N] [--mirror]\n";
  if (words.empty() || words[0] == "--help" || words[0] == "-h") {
    std::fputs(usage.c_str(), stdout);
    return words.empty() ? 2 : 0;
  }
  Words rest(words.begin() + 1, words.end());
  if (words[0] == "info") return bvh_info(rest);
  if (words[0] == "convert") return bvh_convert(rest);
  throw UsageError("bvh: unknown action '" + words[0] + "' (info | convert)");
}

}  // namespace sa::app
