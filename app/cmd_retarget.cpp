// `socialagent retarget --motion IN.bvh --to TARGET.bvh [--map MAP.yaml] --out OUT.bvh`: the
// motion on another humanoid skeleton (data/retarget/retarget.h), written in the target's
// rotation order and unit.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/retarget_file.h"
#include "core/errors.h"
#include "data/motion/bvh.h"

namespace sa::app {
namespace {

// The map file: `target:` and `source:` sections of bone: joint name ("" leaves a bone out); a
// file of bare bone: joint lines is the target's.
RetargetOptions read_map(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such map file", path));
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected bone: joint lines", path));
  RetargetOptions o;
  auto section = [&](const YAML::Node& node, const std::string& name,
                     std::map<std::string, std::string>& into) {
    if (!node.IsMap())
      throw InputError(fmt::format("{}: {}: expected bone: joint lines", path, name));
    for (const auto& kv : node) {
      const std::string bone = kv.first.as<std::string>();
      if (!kv.second.IsScalar() && !kv.second.IsNull())
        throw InputError(fmt::format("{}: {}{}: expected a joint name", path,
                                     name.empty() ? "" : name + ".", bone));
      into[bone] = kv.second.IsNull() ? "" : kv.second.as<std::string>();
    }
  };
  const bool sections = root["target"] || root["source"];
  if (sections) {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key != "target" && key != "source")
        throw InputError(
            fmt::format("{}: '{}': expected the sections target: and source:", path, key));
    }
    if (root["target"]) section(root["target"], "target", o.target_map);
    if (root["source"]) section(root["source"], "source", o.source_map);
  } else {
    section(root, "", o.target_map);
  }
  return o;
}

}  // namespace

int cmd_retarget(const Words& words) {
  Args args(
      words,
      {{"motion", true, false, "the motion (BVH)"},
       {"to", true, false, "the target character: a BVH whose hierarchy and rest pose it has"},
       {"map", true, false, "YAML: bone: joint lines (target: / source: sections)"},
       {"out", true, false, "the retargeted BVH"},
       {"fps", true, false, "resample the output to this rate (default: the motion's)"},
       {"foot-ik", false, false, "keep the feet planted where the motion's are in contact"},
       {"no-ground", false, false,
        "the hips' height scaled by the hip heights' ratio alone (default: the feet as high "
        "above the floor as the motion's, scaled)"},
       {"print-map", false, false, "print what was matched and what was left out"}},
      {}, "retarget");
  if (args.print_help("Puts a motion on another humanoid skeleton.\n")) return 0;
  const std::string in = args.require("motion"), to = args.require("to");
  if (!args.has("out") && !args.has("print-map"))
    throw UsageError("retarget: --out: required (or --print-map alone)");
  RetargetOptions options = args.has("map") ? read_map(args.get("map")) : RetargetOptions{};
  options.foot_ik = args.has("foot-ik");
  options.ground = !args.has("no-ground");
  const double fps = args.has("fps") ? rate_option(args, "fps", "retarget") : 0;
  const RetargetedFile r = retarget_file(in, to, options, fps);
  if (args.has("print-map")) std::fputs(r.map.c_str(), stdout), std::fflush(stdout);
  if (args.has("out")) {
    write_bvh(args.get("out"), motion_to_bvh(r.motion, r.order));
    std::fprintf(stderr, "wrote %s: %d frames at %g fps on %s (%d joints)\n",
                 args.get("out").c_str(), r.motion.frames, r.motion.fps, to.c_str(),
                 r.motion.joints());
  }
  return 0;
}

}  // namespace sa::app
