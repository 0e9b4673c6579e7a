// `socialagent config` (print the resolved config) and `socialagent train`.
#include <cstdio>
#include <stdexcept>

#include "app/commands.h"
#include "app/run_setup.h"

namespace sa::app {

int cmd_config(const Words& words) {
  Args args(words, config_options(), {}, "config");
  if (args.help()) {
    std::fputs(
        ("Prints the fully resolved config (bases merged, overrides applied).\n" + args.usage())
            .c_str(),
        stdout);
    return 0;
  }
  std::fputs(dump_config(config_from_args(args)).c_str(), stdout);
  return 0;
}

int cmd_train(const Words& words) {
  Args args(words, config_options(), {}, "train");
  if (args.help()) {
    std::fputs(("Trains the dual-person diffusion model from a config.\n" + args.usage()).c_str(),
               stdout);
    return 0;
  }
  Config config = config_from_args(args);
  (void)config;
  throw std::runtime_error(
      "train: the config is valid, but the diffusion trainer is not in this build yet (issue 5)");
}

}  // namespace sa::app
