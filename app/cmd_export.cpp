// `socialagent export --motion A.bvh [--motion B.bvh] --out scene.glb [--scale S]`: the people
// of a conversation as one glTF 2.0 scene (data/export/gltf_export.h).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/errors.h"
#include "data/export/gltf_export.h"
#include "data/motion/bvh.h"

namespace sa::app {

int cmd_export(const Words& words) {
  Args args(words,
            {{"motion", true, true, "a person's BVH (repeat for each person)"},
             {"out", true, false, "the .glb to write"},
             {"scale", true, false, "the motion's unit in metres (default 1; 0.01 for cm)"}},
            {}, "export");
  if (args.help())
    return std::fputs(("Writes BVH motions as one glTF 2.0 scene (.glb).\n" + args.usage()).c_str(),
                      stdout),
           0;
  const std::vector<std::string> files = args.all("motion");
  if (files.empty()) throw UsageError("export: --motion: required (a BVH file, once per person)");
  const std::string out = args.require("out");
  double scale = 1.0;
  if (args.has("scale")) {
    char* end = nullptr;
    const std::string text = args.get("scale");
    scale = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(scale > 0))
      throw UsageError(fmt::format("export: --scale: expected a number > 0, got '{}'", text));
  }
  std::vector<GltfPerson> people;
  for (const std::string& f : files) {
    if (!std::filesystem::is_regular_file(f))
      throw InputError(fmt::format("{}: no such BVH file", f));
    people.push_back({std::filesystem::path(f).stem().string(), bvh_to_motion(read_bvh(f))});
    const std::vector<Eigen::Vector3d> rest = rest_positions(people.back().motion.skeleton);
    if (!args.has("scale") && rest[0].y() > 10)
      std::fprintf(stderr,
                   "warning: %s: its root stands %.1f units high: centimetres? (--scale 0.01)\n",
                   f.c_str(), rest[0].y());
  }
  write_glb(out, people, scale);
  std::fprintf(stderr, "wrote %s: %zu %s\n", out.c_str(), people.size(),
               people.size() == 1 ? "person" : "people");
  return 0;
}

}  // namespace sa::app
