#include "app/commands.h"

namespace sa::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"config", "print the resolved config (bases merged, --set applied)", cmd_config},
      {"train", "train the dual-person diffusion model", cmd_train},
  };
  return list;
}

}  // namespace sa::app
