// `socialagent bvh info FILE` and `socialagent bvh convert IN OUT [--fps N] [--mirror]`.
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

namespace sa::app {
namespace {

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
