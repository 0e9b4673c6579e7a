// `socialagent export --motion A.bvh [--motion B.bvh] --out scene.glb [--scale S]`: the people
// of a conversation as one glTF 2.0 scene (data/export/gltf_export.h); `export --motion A.bvh
// --smpl A.npz [--scale S]`: a BVH on an SMPL-H or SMPL-X skeleton back to the body model's
// parameters (data/smpl/smpl.h).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/errors.h"
#include "data/export/gltf_export.h"
#include "data/motion/bvh.h"
#include "data/smpl/smpl.h"

namespace sa::app {

int cmd_export(const Words& words) {
  Args args(words,
            {{"motion", true, true, "a person's BVH (repeat for each person)"},
             {"out", true, false, "the .glb to write"},
             {"smpl", true, false,
              "the .npz to write instead: the body model's parameters of one BVH on an SMPL-H "
              "(52 joints: Seamless Interaction's layout) or SMPL-X skeleton (55: BEAT2's)"},
             {"model", true, false,
              "with --smpl: the body-model file whose shape parameters (betas) are fitted to "
              "the BVH's rest skeleton, so bvh from-smpl --model of the output gives it back "
              "(default: betas zero)"},
             {"scale", true, false, "the motion's unit in metres (default 1; 0.01 for cm)"}},
            {}, "export");
  if (args.print_help("Writes BVH motions as one glTF 2.0 scene (.glb).\n")) return 0;
  const std::vector<std::string> files = args.all("motion");
  if (files.empty()) throw UsageError("export: --motion: required (a BVH file, once per person)");
  double scale = 1.0;
  if (args.has("scale")) {
    char* end = nullptr;
    const std::string text = args.get("scale");
    scale = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(scale > 0))
      throw UsageError(fmt::format("export: --scale: expected a number > 0, got '{}'", text));
  }
  if (args.has("smpl")) {
    if (files.size() != 1) throw UsageError("export: --smpl: one --motion (one person per .npz)");
    if (!std::filesystem::is_regular_file(files[0]))
      throw InputError(fmt::format("{}: no such BVH file", files[0]));
    const Motion m = bvh_to_motion(read_bvh(files[0]));
    const auto model = smpl_model_for_joints(m.joints());
    if (!model)
      throw InputError(
          fmt::format("{}: {} joints: an SMPL-H skeleton has 52 and an SMPL-X one 55 (bvh "
                      "from-smpl writes them)",
                      files[0], m.joints()));
    SmplTake take = motion_to_smpl_take(m, *model, scale, files[0]);
    if (args.has("model")) {
      double miss = 0;
      const SmplModelFile file = read_smpl_model_file(args.get("model"), *model);
      take.betas =
          fit_smpl_betas(file, smpl_rest_of_motion(m, *model, scale, files[0]), 300, &miss);
      // The translation is the root less the model's pelvis with these betas.
      const SmplRest rest = smpl_rest(file, take.betas);
      const Eigen::Vector3d own = scale * m.skeleton.offsets[m.skeleton.find("pelvis")];
      for (auto& t : take.translation) t += own - rest.joints[0];
      std::fprintf(stderr,
                   "%s: betas: %zu fitted to the BVH's rest joints (%s), the largest joint "
                   "%.2g m off\n",
                   files[0].c_str(), take.betas.size(), args.get("model").c_str(), miss);
    }
    write_npz(args.get("smpl"), smpl_take_arrays(take));
    std::fprintf(stderr, "wrote %s: %s, %d frames at %g fps (%s layout)\n",
                 args.get("smpl").c_str(), smpl_model_name(*model), take.frames, take.fps,
                 take.layout.c_str());
    return 0;
  }
  const std::string out = args.require("out");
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
