#include "app/commands.h"

namespace sa::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"config", "print the resolved config (bases merged, --set applied)", cmd_config},
      {"bvh", "inspect (info) or resample/mirror (convert) a BVH file", cmd_bvh},
      {"retarget", "put a motion on another humanoid skeleton (Mixamo, Unreal, your own rig)",
       cmd_retarget},
      {"export", "write BVH motions as one glTF 2.0 scene (.glb) for Blender, Unity, Unreal, web",
       cmd_export},
      {"audio", "compute one audio file's features (mel or WavLM) at 30 fps", cmd_audio},
      {"dataset", "write a manifest (photoreal | interact release) or a synthetic corpus",
       cmd_dataset},
      {"preprocess", "build the HDF5 clip store from a manifest", cmd_preprocess},
      {"train", "train the dual-person diffusion model", cmd_train},
      {"direct", "run the Social Agent director over a conversation (a signals file)", cmd_direct},
      {"generate", "generate both people's motion for a conversation (BVH, signals, video)",
       cmd_generate},
      {"stream", "both people's motion as their audio arrives (JSON lines; BVH at the end)",
       cmd_stream},
      {"train-fgd", "train the FGD feature extractor on the store's real clips", cmd_train_fgd},
      {"evaluate", "metrics of generated conversations against the test split (metrics.json/md)",
       cmd_evaluate},
      {"constraints", "how far generated conversations are from their director's targets",
       cmd_constraints},
      {"sweep", "run an ablation sweep and write its reports (report.md, report.csv, plots)",
       cmd_sweep},
      {"report", "an HTML page: video, the director's timeline, metrics, training curve",
       cmd_report},
      {"judge", "LLM-as-a-judge scores of directions (layout plausibility, behaviour)", cmd_judge},
  };
  return list;
}

}  // namespace sa::app
