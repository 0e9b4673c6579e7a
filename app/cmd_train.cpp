// `socialagent train --config FILE [--resume]`.
#include <fmt/format.h>

#include <cstdio>

#include "app/commands.h"
#include "app/run_setup.h"
#include "core/log.h"
#include "train/trainer.h"

namespace sa::app {

int cmd_train(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.push_back({"resume", false, false, "continue from <run.dir>/checkpoints/last.pt"});
  Args args(words, specs, {}, "train");
  if (args.print_help(
          "Trains the dual-person diffusion model from a config. Data parallel when started\n"
          "with RANK, WORLD_SIZE, MASTER_ADDR and MASTER_PORT set (docs/training.md: several\n"
          "processes or machines).\n"))
    return 0;
  Config config = config_from_args(args);
  RuntimeInfo runtime = apply_runtime(config.runtime);
  Distributed dist = Distributed::from_environment(runtime.cuda);
  std::string dir = run_dir(config);
  if (dist.main()) {
    prepare_run_dir(config, join_command("train", words));
    log::set_file(dir + "/log.txt");
  } else {
    log::set_level(log::Level::kWarn);
  }
  TrainOptions options;
  options.resume = args.has("resume");
  TrainResult r = train_model(config, dir, options, dist);
  if (dist.main()) {
    log::info("trained {} steps: loss {:.5f}{}; checkpoint {}", r.steps, r.final_loss,
              r.val_loss >= 0 ? fmt::format(", val_loss {:.5f}", r.val_loss) : "",
              r.last_checkpoint);
  }
  return 0;
}

}  // namespace sa::app
