#include "app/commands.h"

namespace sa::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"config", "print the resolved config (bases merged, --set applied)", cmd_config},
      {"bvh", "inspect (info) or resample/mirror (convert) a BVH file", cmd_bvh},
      {"audio", "compute one audio file's features (mel or WavLM) at 30 fps", cmd_audio},
      {"dataset", "write a manifest for a dataset release (photoreal | interact)", cmd_dataset},
      {"preprocess", "build the HDF5 clip store from a manifest", cmd_preprocess},
      {"train", "train the dual-person diffusion model", cmd_train},
      {"direct", "run the Social Agent director over a conversation (a signals file)", cmd_direct},
      {"generate", "generate both people's motion for a conversation (BVH, signals, video)",
       cmd_generate},
  };
  return list;
}

}  // namespace sa::app
