// Entry point of the `socialagent` executable: dispatch to a subcommand and turn every
// failure into one line on stderr (exit 2 for bad input, 1 for internal errors).
#pragma once

namespace sa::app {

int run_cli(int argc, char** argv);

}  // namespace sa::app
