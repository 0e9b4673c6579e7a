// The subcommands of `socialagent`: each a function from its argument words to an exit code.
#pragma once

#include <string>
#include <vector>

namespace sa::app {

using Words = std::vector<std::string>;

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Words& args);
};

// Every subcommand, in the order `--help` lists them.
const std::vector<Command>& commands();

int cmd_config(const Words& args);
int cmd_train(const Words& args);
int cmd_generate(const Words& args);
int cmd_direct(const Words& args);
int cmd_train_fgd(const Words& args);
int cmd_evaluate(const Words& args);
int cmd_constraints(const Words& args);
int cmd_judge(const Words& args);
int cmd_sweep(const Words& args);
int cmd_report(const Words& args);
int cmd_stream(const Words& args);
int cmd_audio(const Words& args);
int cmd_bvh(const Words& args);
int cmd_retarget(const Words& args);
int cmd_export(const Words& args);
int cmd_dataset(const Words& args);
int cmd_preprocess(const Words& args);

}  // namespace sa::app
