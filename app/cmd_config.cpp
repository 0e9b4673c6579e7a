// `socialagent config --config FILE`: print the resolved config.
#include <cstdio>

#include "app/commands.h"
#include "app/run_setup.h"

namespace sa::app {

int cmd_config(const Words& words) {
  Args args(words, config_options(), {}, "config");
  if (args.print_help("Prints the fully resolved config (bases merged, overrides applied).\n"))
    return 0;
  std::fputs(dump_config(config_from_args(args)).c_str(), stdout);
  return 0;
}

}  // namespace sa::app
