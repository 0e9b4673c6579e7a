// `socialagent bvh info FILE`, `socialagent bvh convert IN OUT [--fps N] [--mirror]` and
// `socialagent bvh from-smpl IN.npz --out OUT.bvh [--model MODEL.npz] [--order O] [--unit U]`.
#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/bvh_info.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "core/errors.h"
#include "data/motion/bvh.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/smpl/smpl.h"

namespace sa::app {
namespace {

// --order's rotation order, `fallback` without it; UsageError naming `command` otherwise.
EulerOrder order_option(const Args& args, const std::string& command, const EulerOrder& fallback) {
  if (!args.has("order")) return fallback;
  try {
    return parse_euler_order(args.get("order"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(command + ": --order: " + e.what());
  }
}

int bvh_convert(const Words& words) {
  Args args(words,
            {{"fps", true, false, "resample to this frame rate"},
             {"mirror", false, false, "mirror left and right"},
             {"mirror-pair", true, true, "an extra LEFT=RIGHT joint pair for --mirror"},
             {"order", true, false, "rotation channel order to write (default: the input's)"}},
            {"IN", "OUT"}, "bvh convert");
  if (args.print_help("Resamples and/or mirrors a BVH file.\n")) return 0;
  Bvh bvh = read_bvh(args.positionals()[0]);
  Motion m = bvh_to_motion(bvh);
  if (args.has("fps")) m = resample(m, rate_option(args, "fps", "bvh convert"));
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
  write_bvh(args.positionals()[1],
            motion_to_bvh(m, order_option(args, "bvh convert", bvh_rotation_order(bvh))));
  std::fprintf(stderr, "wrote %s: %d frames at %g fps\n", args.positionals()[1].c_str(), m.frames,
               m.fps);
  return 0;
}

// "m", "cm" or "mm" in metres.
double unit_metres(const std::string& unit, const std::string& command) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  throw UsageError(fmt::format("{}: --unit: expected m, cm or mm, got '{}'", command, unit));
}

int bvh_from_smpl(const Words& words) {
  Args args(words,
            {{"out", true, false, "the BVH to write"},
             {"model", true, false,
              "the body-model file (SMPLH_*.npz / SMPLX_*.npz) whose rest skeleton, with the "
              "take's betas, the BVH gets (default: a neutral skeleton, docs/data.md)"},
             {"order", true, false, "the rotation channels' order (default ZXY)"},
             {"unit", true, false, "the length unit written: m (default), cm or mm"},
             {"fps", true, false,
              "the take's frame rate where the file does not say it (Seamless; default 30)"}},
            {"IN"}, "bvh from-smpl");
  if (args.print_help("Writes an SMPL-H or SMPL-X take (.npz: BEAT2's or Seamless "
                      "Interaction's layout) as a BVH with the models' joint names.\n"))
    return 0;
  const std::string in = args.positionals()[0], out = args.require("out");
  const EulerOrder order = order_option(args, "bvh from-smpl", parse_euler_order("ZXY"));
  const double unit = args.has("unit") ? unit_metres(args.get("unit"), "bvh from-smpl") : 1.0;
  const double fps = args.has("fps") ? rate_option(args, "fps", "bvh from-smpl") : 30.0;
  const SmplTake take = read_smpl_take(in, fps);
  const SmplRest rest = args.has("model")
                            ? smpl_rest_from_model_file(args.get("model"), take.model, take.betas)
                            : smpl_neutral_rest(take.model);
  int invalid = 0;
  for (bool v : take.valid) invalid += !v;
  std::fprintf(stderr, "%s: %s (%s layout), %d frames at %g fps; rest skeleton: %s\n", in.c_str(),
               smpl_model_name(take.model), take.layout.c_str(), take.frames, take.fps,
               rest.source.c_str());
  if (invalid)
    std::fprintf(stderr,
                 "warning: %s: %d of %d frames are marked not valid (is_valid): written as given\n",
                 in.c_str(), invalid, take.frames);
  write_bvh(out, motion_to_bvh(smpl_take_to_motion(take, rest, unit), order));
  std::fprintf(stderr, "wrote %s: %d joints, %d frames\n", out.c_str(),
               smpl_joint_count(take.model), take.frames);
  return 0;
}

}  // namespace

int cmd_bvh(const Words& words) {
  const std::string usage =
      "usage: socialagent bvh info FILE | bvh convert IN OUT [--fps N] [--mirror] | bvh "
      "from-smpl IN.npz --out OUT.bvh [--model MODEL.npz]\n";
  if (words.empty() || words[0] == "--help" || words[0] == "-h") {
    std::fputs(usage.c_str(), stdout);
    return words.empty() ? 2 : 0;
  }
  Words rest(words.begin() + 1, words.end());
  if (words[0] == "info") return bvh_info(rest);
  if (words[0] == "convert") return bvh_convert(rest);
  if (words[0] == "from-smpl") return bvh_from_smpl(rest);
  throw UsageError("bvh: unknown action '" + words[0] + "' (info | convert | from-smpl)");
}

}  // namespace sa::app
