// `socialagent train-fgd`, `socialagent evaluate`, `socialagent constraints` and
// `socialagent judge`.
#include <fmt/format.h>

#include <cstdio>
#include <numeric>

#include "agent/judge.h"
#include "agent/llm_client.h"
#include "agent/prompts.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/run_setup.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"
#include "core/log.h"
#include "data/dataset/clip_store.h"
#include "data/motion/bvh.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "eval/constraint_errors.h"
#include "eval/evaluate.h"
#include "eval/fgd.h"
#include "scene/conversation.h"

namespace sa::app {

int cmd_train_fgd(const Words& words) {
  Args args(words, config_options(), {}, "train-fgd");
  if (args.print_help("Trains the FGD feature extractor (a motion autoencoder) on data.store.\n"))
    return 0;
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  eval::FgdInfo info = eval::train_fgd_extractor(config);
  std::fputs(
      fmt::format("reconstruction MSE {:.4f} (mean-window baseline {:.4f}) on held-out windows\n",
                  info.reconstruction_mse, info.baseline_mse)
          .c_str(),
      stdout);
  return 0;
}

int cmd_evaluate(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.insert(specs.end(), {{"generated", true, true,
                              "a folder of generate outputs, one sub-folder per session"},
                             {"length-unit", true, true,
                              "the BVH length unit: m, cm, mm, inch or auto (default; one for "
                              "all folders or one per --generated, in order)"},
                             {"pool", false, false,
                              "folders of one name (runs/seed0/generator, runs/seed1/generator) "
                              "are samplings of one system: scored together, each also alone "
                              "(metrics.md \"Samplings\")"},
                             {"genea", false, false,
                              "also GENEA's numerical evaluation in full (average acceleration "
                              "and jerk in cm at 30 fps, histograms; the Hellinger distances are "
                              "in the main table without it)"},
                             {"out", true, false, "the report folder"}});
  Args args(words, specs, {}, "evaluate");
  if (args.print_help("Scores generated conversations against the test split's real ones.\n"))
    return 0;
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  const std::string out = args.require("out");
  std::vector<std::string> dirs = args.all("generated");
  if (dirs.empty()) throw UsageError("evaluate: give at least one --generated DIR");
  eval::Report report =
      eval::evaluate(config, dirs, args.all("length-unit"), args.has("genea"), args.has("pool"));
  eval::write_report(out, report);
  std::fputs(report.markdown.substr(0, report.markdown.find("\nValues")).c_str(), stdout);
  log::info("wrote {}/metrics.json and {}/metrics.md", out, out);
  return 0;
}

int cmd_constraints(const Words& words) {
  std::vector<OptionSpec> specs = {
      {"generated", true, true,
       "a generate output (person_a.bvh, person_b.bvh, signals.json, rounds.jsonl)"},
      {"targets", true, false,
       "score against this output's targets instead of each folder's own (e.g. the directed "
       "run's, for an undirected one)"},
      {"config", true, false,
       "for a folder whose signals.json has no head_axis (another tool's output): read the "
       "head's facing on the mean pose of this config's data.store (default: the body's rest "
       "forward)"},
      {"set", true, false, "override a config key of --config (repeatable)"}};
  Args args(words, specs, {}, "constraints");
  if (args.print_help("Prints, as JSON, each generated conversation's gaze angle on its gaze "
                      "frames and its root error where moves end (eval/README.md).\n"))
    return 0;
  std::vector<std::string> dirs = args.all("generated");
  if (dirs.empty()) throw UsageError("constraints: give at least one --generated DIR");
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& dir : dirs) {
    const Conversation conversation = read_conversation(dir);
    Motion m[2];
    for (int p = 0; p < 2; ++p) m[p] = bvh_to_motion(conversation.person[p]);
    const std::string from = args.has("targets") ? args.get("targets") : dir;
    eval::SessionTargets t = eval::read_session_targets(from, m[0].fps);
    if (t.empty())
      throw InputError(
          fmt::format("{}: no gaze signals or move targets (signals.json, "
                      "rounds.jsonl)",
                      from));
    const Eigen::Vector3d forward =
        skeleton_forward(m[0].skeleton, find_mirror_pairs(m[0].skeleton));
    const int head = joint_sets(m[0].skeleton).head;
    // The head's facing gaze was steered with; else as evaluate reads it, or the rest forward.
    std::optional<Eigen::Vector3d> axis =
        steered_head_axis(conversation.signals, conversation_signals_path(dir));
    if (!axis && args.has("config")) {
      const Config c = load_config(args.get("config"), args.all("set"));
      axis = neutral_head_axis(m[0].skeleton, head, ClipStore(c.data.store).motion_mean(), forward);
    }
    eval::ConstraintErrors e;
    eval::add_constraint_errors(e, m, t, head, forward, axis);
    out[dir] = e.to_json();
    out[dir]["targets_from"] = from;
  }
  std::fputs((out.dump(1) + "\n").c_str(), stdout);
  return 0;
}

int cmd_judge(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.insert(specs.end(), {{"direction", true, true, "a signals file from direct or generate"},
                             {"out", true, false, "the report folder"}});
  Args args(words, specs, {}, "judge");
  if (args.print_help("Scores directions with an LLM judge (agent.backend openai or mock).\n"))
    return 0;
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  if (config.agent.backend != "openai" && config.agent.backend != "mock" &&
      !(config.agent.backend == "auto" && !config.agent.base_url.empty()))
    throw ConfigError(
        config.source_file +
        ": agent.backend: the judge needs an LLM (openai with agent.base_url, or mock)");
  auto client = agent::make_llm_client(config.agent, run_dir(config));
  agent::PromptLibrary prompts(config.agent);
  nlohmann::json all = nlohmann::json::array();
  std::string md =
      "| direction | layout plausibility | behaviour appropriateness (mean) | rounds judged |\n| "
      "--- | --- | --- | --- |\n";
  for (const std::string& path : args.all("direction")) {
    const nlohmann::json d = read_json_file(path);
    agent::JudgeScores s = agent::judge_direction(*client, prompts, d);
    all.push_back({{"direction", path},
                   {"layout", s.layout ? nlohmann::json(*s.layout) : nlohmann::json()},
                   {"behaviour", s.behaviour},
                   {"behaviour_mean",
                    s.behaviour.empty() ? nlohmann::json() : nlohmann::json(s.mean_behaviour())},
                   {"replies", s.record}});
    md += fmt::format("| {} | {} | {} | {} |\n", path, s.layout ? std::to_string(*s.layout) : "—",
                      s.behaviour.empty() ? "—" : fmt::format("{:.2f}", s.mean_behaviour()),
                      s.behaviour.size());
  }
  const std::string out = args.require("out");
  write_file_atomic(out + "/judge.json", nlohmann::json({{"judge_model", config.agent.model},
                                                         {"backend", client->backend_name()},
                                                         {"directions", all}})
                                                 .dump(1) +
                                             "\n");
  write_file_atomic(out + "/judge.md", md);
  std::fputs(md.c_str(), stdout);
  return 0;
}

}  // namespace sa::app
