#include "app/run_setup.h"

#include "core/log.h"

namespace sa::app {

Config config_from_args(const Args& args) {
  return load_config(args.require("config"), args.all("set"));
}

RunSetup start_run(const Args& args, const std::string& command_line) {
  RunSetup setup;
  setup.config = config_from_args(args);
  setup.runtime = apply_runtime(setup.config.runtime);
  setup.run_dir = prepare_run_dir(setup.config, command_line);
  log::set_file(setup.run_dir + "/log.txt");
  log::info("run directory {}", setup.run_dir);
  return setup;
}

std::string join_command(const std::string& command, const Words& words) {
  std::string line = "socialagent " + command;
  for (const auto& w : words) line += " " + w;
  return line;
}

}  // namespace sa::app
