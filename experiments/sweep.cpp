#include "experiments/sweep.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "core/config.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/runtime.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/manifest.h"
#include "experiments/report.h"
#include "experiments/run_summary.h"
#include "scene/conversation.h"

namespace sa::exp {
namespace {

namespace fs = std::filesystem;

std::string safe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '=' && c != '-' &&
        c != '_')
      c = '_';
  return s;
}

struct TestSession {
  std::string id;
};

std::vector<TestSession> test_sessions(const Config& config) {
  ClipStore store(config.data.store);
  Manifest m = read_manifest(config.data.manifest);
  std::vector<TestSession> out;
  for (const SessionEntry* e : split_sessions(m, store, "test"))
    if (e->people.size() == 2) out.push_back({e->id});
  if (out.empty())
    throw InputError(
        fmt::format("{}: no two-person test sessions to sweep over", config.data.store));
  return out;
}

// Runs argv as a child process, its output appended to `log`; returns its exit status.
int run_child(const std::vector<std::string>& argv, const std::string& log) {
  {
    std::string line = "$";
    for (const auto& a : argv) line += " " + a;
    FILE* f = std::fopen(log.c_str(), "a");
    if (f) std::fprintf(f, "%s\n", line.c_str()), std::fclose(f);
  }
  pid_t pid = fork();
  if (pid == 0) {
    int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2), ::close(fd);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A run's overrides of the base config: the sweep's `set`, the axis values, the seed.
std::vector<std::string> run_overrides(const Sweep& s, const SweepRun& r) {
  std::vector<std::string> o = s.set;
  o.insert(o.end(), r.overrides.begin(), r.overrides.end());
  o.push_back(fmt::format("runtime.seed={}", r.seed));
  return o;
}

std::vector<std::string> config_args(const Sweep& s, const SweepRun& r) {
  std::vector<std::string> a = {"--config", s.config};
  for (const auto& o : run_overrides(s, r)) a.insert(a.end(), {"--set", o});
  return a;
}

// What a model is trained from: the config without the sections that only generation,
// the director and evaluation read (so runs that differ only there share one model).
std::string training_key(Config c) {
  c.run = RunConfig{};
  c.infer = InferConfig{};
  c.agent = AgentConfig{};
  c.eval = EvalConfig{};
  c.stream = StreamConfig{};
  return sha256_hex(dump_config(c)).substr(0, 16);
}

// The checkpoint a run samples from: the base config's, or, when the run changes what the
// model is trained from (diffusion.prediction, train.loss_*, ...), a model trained for it
// under <sweep out>/models/<training key> (shared by every run with the same key, resumable).
std::string run_checkpoint(const Sweep& s, const SweepRun& r, const std::string& exe,
                           const std::string& base_checkpoint, const std::string& log_file,
                           bool* ok) {
  *ok = true;
  const std::string key = training_key(load_config(s.config, run_overrides(s, r)));
  if (key == training_key(load_config(s.config, s.set))) return base_checkpoint;
  const std::string dir = s.out + "/models/" + key, last = dir + "/checkpoints/last.pt";
  if (fs::is_regular_file(dir + "/trained")) return last;
  std::vector<std::string> argv = {exe, "train"};
  for (const auto& a : config_args(s, r)) argv.push_back(a);
  argv.insert(argv.end(), {"--set", "run.dir=" + dir});
  if (fs::is_regular_file(last)) argv.push_back("--resume");
  log::info("sweep {}: {} trains its own model -> {}", s.name, r.id, dir);
  if (int rc = run_child(argv, log_file)) {
    log::warn("sweep {}: {} failed in train (exit {}); see {}", s.name, r.id, rc, log_file);
    *ok = false;
    return {};
  }
  write_file_atomic(dir + "/trained", r.id + "\n");
  return last;
}

// The director's LLM use over a run's generated sessions (their signals.json "agent" records).
struct LlmUsage {
  std::string backend;
  long calls = 0, failures = 0, cache_hits = 0;
};

LlmUsage llm_usage(const std::string& generated, const std::vector<TestSession>& sessions) {
  LlmUsage u;
  for (const TestSession& t : sessions) {
    const nlohmann::json sj = read_conversation_signals(generated + "/" + t.id);
    if (!sj.is_object() || !sj.contains("agent") || !sj["agent"].is_object()) continue;
    u.backend = sj["agent"].value("backend", "");
    // A named copy: items() of the temporary value() returns would dangle in the loop.
    const nlohmann::json usage = sj["agent"].value("usage", nlohmann::json::object());
    for (const auto& [m, x] : usage.items())
      u.cache_hits += x.value("cache_hits", 0), u.calls += x.value("calls", 0),
          u.failures += x.value("failures", 0);
  }
  return u;
}

// One run: (train when its model differs), generate every test session, evaluate, judge;
// done.json last.
bool execute_run(const Sweep& s, const SweepRun& r, const std::vector<TestSession>& sessions,
                 const std::string& exe, const std::string& base_checkpoint) {
  const std::string dir = s.out + "/runs/" + r.id;
  if (fs::is_regular_file(dir + "/done.json")) {
    log::info("sweep {}: {} finished earlier; skipped", s.name, r.id);
    return true;
  }
  if (fs::exists(dir)) {
    log::info("sweep {}: {} was left half-finished; redoing it", s.name, r.id);
    fs::remove_all(dir);
  }
  fs::create_directories(dir);
  const std::string log_file = dir + "/log.txt";
  bool trained = true;
  const std::string checkpoint = run_checkpoint(s, r, exe, base_checkpoint, log_file, &trained);
  if (!trained) return false;
  std::vector<std::string> cfg = config_args(s, r);
  if (checkpoint != base_checkpoint)
    cfg.insert(cfg.end(), {"--set", "infer.checkpoint=" + checkpoint});
  Config resolved = load_config(s.config, run_overrides(s, r));
  resolved.infer.checkpoint = checkpoint;
  const std::string yaml = dump_config(resolved);
  write_file_atomic(dir + "/config.yaml", yaml);
  auto fail = [&](const std::string& step, int rc) {
    log::warn("sweep {}: {} failed in {} (exit {}); see {}", s.name, r.id, step, rc, log_file);
    return false;
  };
  // The test split exactly as `generate --split test` makes it (each session's transcript and
  // motion states), so a run's row and the quickstart's of the same settings agree.
  std::vector<std::string> argv = {exe, "generate"};
  argv.insert(argv.end(), cfg.begin(), cfg.end());
  argv.insert(argv.end(),
              {"--split", "test", "--seed", std::to_string(r.seed), "--out", dir + "/generated"});
  if (int rc = run_child(argv, log_file)) return fail("generate", rc);
  const LlmUsage usage = llm_usage(dir + "/generated", sessions);
  // A director whose every request failed directed nothing: its row would be the Scene
  // Designer's default under the LLM's name.
  if (usage.calls > 0 && usage.failures >= usage.calls) {
    log::warn("sweep {}: {}: all {} LLM requests failed (is the endpoint up? {}); see {}", s.name,
              r.id, usage.calls, resolved.agent.base_url, log_file);
    return false;
  }
  std::vector<std::string> ev = {exe, "evaluate"};
  ev.insert(ev.end(), cfg.begin(), cfg.end());
  ev.insert(ev.end(), {"--generated", dir + "/generated", "--out", dir + "/eval"});
  if (int rc = run_child(ev, log_file)) return fail("evaluate", rc);
  nlohmann::json done =
      run_summary(r, nlohmann::json::parse(read_file(dir + "/eval/metrics.json")));
  if (s.judge) {
    std::vector<std::string> jv = {exe, "judge"};
    jv.insert(jv.end(), cfg.begin(), cfg.end());
    for (const auto& o : s.judge_set) jv.insert(jv.end(), {"--set", o});
    for (const TestSession& t : sessions)
      jv.insert(jv.end(), {"--direction", conversation_signals_path(dir + "/generated/" + t.id)});
    jv.insert(jv.end(), {"--out", dir + "/judge"});
    if (int rc = run_child(jv, log_file)) return fail("judge", rc);
    done["judge"] = judge_summary(nlohmann::json::parse(read_file(dir + "/judge/judge.json")));
  }
  done["provenance"] = {{"config_sha256", sha256_hex(yaml)},
                        {"git_commit", git_commit()},
                        {"seed", r.seed},
                        {"checkpoint", checkpoint},
                        {"checkpoint_sha256", sha256_hex(read_file(checkpoint))},
                        {"llm_backend", usage.backend},
                        {"llm_calls", usage.calls},
                        {"llm_failures", usage.failures},
                        {"llm_cache_hits", usage.cache_hits}};
  write_file_atomic(dir + "/done.json", done.dump(1) + "\n");
  log::info("sweep {}: {} done", s.name, r.id);
  return true;
}

// A variant sampled at more than one seed, once more with all its samplings scored together
// (`evaluate --pool`: the runs' folders share the name `generated`) into
// <out>/pooled/<variant>/: eval/ and done.json (the runs' summary, with their seeds). Redone when
// a run finished after it; skipped while a seed has not finished.
void pool_seeds(const Sweep& s, const std::string& exe) {
  for (const auto& [id, runs] : seed_variants(s)) {
    if (runs.size() < 2) continue;
    const std::string dir = s.out + "/pooled/" + id, done_file = dir + "/done.json";
    bool all = true, fresh = fs::is_regular_file(done_file);
    for (const SweepRun* r : runs) {
      const std::string f = s.out + "/runs/" + r->id + "/done.json";
      all = all && fs::is_regular_file(f);
      fresh = fresh && all && fs::last_write_time(f) <= fs::last_write_time(done_file);
    }
    if (!all) {
      log::warn("sweep {}: {} is not pooled over its seeds: a seed has not finished", s.name, id);
      continue;
    }
    if (fresh) continue;
    fs::create_directories(dir);
    std::vector<std::string> ev = {exe, "evaluate", "--pool"};
    for (const auto& a : config_args(s, *runs[0])) ev.push_back(a);
    nlohmann::json seeds = nlohmann::json::array();
    for (const SweepRun* r : runs) {
      ev.insert(ev.end(), {"--generated", s.out + "/runs/" + r->id + "/generated"});
      seeds.push_back(r->seed);
    }
    ev.insert(ev.end(), {"--out", dir + "/eval"});
    if (int rc = run_child(ev, dir + "/log.txt")) {
      log::warn("sweep {}: pooling {} failed in evaluate (exit {}); see {}/log.txt", s.name, id, rc,
                dir);
      continue;
    }
    nlohmann::json done =
        run_summary(*runs[0], nlohmann::json::parse(read_file(dir + "/eval/metrics.json")));
    done["id"] = id;
    done.erase("seed");
    done["seeds"] = seeds;
    write_file_atomic(done_file, done.dump(1) + "\n");
    log::info("sweep {}: {} pooled over {} seeds", s.name, id, runs.size());
  }
}

void write_slurm(const Sweep& s, const std::string& exe) {
  std::string ids;
  for (const SweepRun& r : s.runs) ids += " '" + r.id + "'";
  std::string script = fmt::format(
      "#!/usr/bin/env bash\n"
      "# One array task per run of sweep '{0}'. Submit:  sbatch {1}/slurm.sh\n"
      "# then, when all tasks are done:  {2} sweep --config {3} --report\n"
      "#SBATCH --job-name=sweep-{0}\n#SBATCH --array=0-{4}\n#SBATCH --output={1}/slurm-%A_%a.out\n"
      "set -euo pipefail\nids=({5})\nexec {2} sweep --config {3} --only "
      "\"${{ids[$SLURM_ARRAY_TASK_ID]}}\"\n",
      s.name, s.out, exe, s.file, s.runs.size() - 1, ids.substr(1));
  write_file_atomic(s.out + "/slurm.sh", script);
  fs::permissions(s.out + "/slurm.sh", fs::perms::owner_exec, fs::perm_options::add);
  log::info("wrote {}/slurm.sh: {} array tasks", s.out, s.runs.size());
}

}  // namespace

std::string variant_id(const SweepRun& r) {
  const std::string tail = fmt::format("seed={}", r.seed);
  std::string id = r.id.substr(0, r.id.size() - std::min(r.id.size(), tail.size()));
  while (id.size() >= 2 && id.compare(id.size() - 2, 2, "__") == 0) id.resize(id.size() - 2);
  return id.empty() ? "all" : id;
}

std::vector<std::pair<std::string, std::vector<const SweepRun*>>> seed_variants(const Sweep& s) {
  std::vector<std::pair<std::string, std::vector<const SweepRun*>>> out;
  for (const SweepRun& r : s.runs) {
    const std::string id = variant_id(r);
    if (out.empty() || out.back().first != id) out.push_back({id, {}});
    out.back().second.push_back(&r);
  }
  return out;
}

Sweep read_sweep(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  const YAML::Node n = root["sweep"];
  if (!n || !n.IsMap()) throw ConfigError(path + ": sweep: expected a mapping");
  auto where = [&](const std::string& key) { return fmt::format("{}: sweep.{}", path, key); };
  Sweep s;
  s.file = path;
  s.name = n["name"] ? n["name"].as<std::string>() : fs::path(path).stem().string();
  if (!n["config"]) throw ConfigError(where("config") + ": required (the base config)");
  fs::path cfg = n["config"].as<std::string>();
  s.config = cfg.is_absolute() ? cfg.string()
                               : (fs::path(path).parent_path() / cfg).lexically_normal().string();
  if (!fs::is_regular_file(s.config))
    throw InputError(where("config") + ": no such file '" + s.config + "'");
  s.out = n["out"] ? n["out"].as<std::string>() : "runs/sweeps/" + s.name;
  for (const auto& v : n["set"]) s.set.push_back(v.as<std::string>());
  s.judge = n["judge"] && n["judge"].as<bool>();
  for (const auto& v : n["judge_set"]) s.judge_set.push_back(v.as<std::string>());
  std::vector<int64_t> seeds;
  for (const auto& v : n["seeds"]) seeds.push_back(v.as<int64_t>());
  if (seeds.empty()) seeds.push_back(0);
  // Each axis: {key, values} or {name, variants: {label: [key=value, ...]}}.
  std::vector<std::vector<std::pair<std::string, std::vector<std::string>>>>
      levels;  // per axis: (label, overrides)
  const YAML::Node axes = n["axes"];
  if (!axes || !axes.IsSequence() || axes.size() == 0)
    throw ConfigError(where("axes") + ": expected a non-empty list");
  for (size_t i = 0; i < axes.size(); ++i) {
    const YAML::Node a = axes[i];
    std::vector<std::pair<std::string, std::vector<std::string>>> lv;
    if (a["key"]) {
      const std::string key = a["key"].as<std::string>();
      s.axes.push_back(key);
      if (!a["values"] || !a["values"].IsSequence() || a["values"].size() == 0)
        throw ConfigError(
            fmt::format("{}[{}].values: expected a non-empty list", where("axes"), i));
      for (const auto& v : a["values"])
        lv.push_back({v.as<std::string>(), {key + "=" + v.as<std::string>()}});
    } else if (a["variants"] && a["variants"].IsMap()) {
      s.axes.push_back(a["name"] ? a["name"].as<std::string>() : fmt::format("axis{}", i));
      for (const auto& kv : a["variants"]) {
        std::vector<std::string> o;
        for (const auto& v : kv.second) o.push_back(v.as<std::string>());
        lv.push_back({kv.first.as<std::string>(), o});
      }
    } else {
      throw ConfigError(
          fmt::format("{}[{}]: expected {{key, values}} or {{name, variants}}", where("axes"), i));
    }
    levels.push_back(lv);
  }
  // The cartesian product, first axis slowest, then the seeds.
  std::vector<size_t> at(levels.size(), 0);
  while (true) {
    for (int64_t seed : seeds) {
      SweepRun r;
      r.seed = seed;
      std::string id;
      for (size_t k = 0; k < levels.size(); ++k) {
        const auto& [label, o] = levels[k][at[k]];
        r.overrides.insert(r.overrides.end(), o.begin(), o.end());
        r.axis_values.push_back({s.axes[k], label});
        id += safe(s.axes[k] + "=" + label) + "__";
      }
      r.id = id + fmt::format("seed={}", seed);
      s.runs.push_back(r);
    }
    size_t k = levels.size();
    while (k > 0 && ++at[k - 1] == levels[k - 1].size()) at[--k] = 0;
    if (k == 0) break;
  }
  // Every run's config must load: a typo fails here, before any work.
  for (const SweepRun& r : s.runs) load_config(s.config, run_overrides(s, r));
  return s;
}

int run_sweep(const Sweep& s, const SweepOptions& options) {
  std::string exe = options.executable;
  if (exe.empty()) exe = fs::read_symlink("/proc/self/exe").string();
  fs::create_directories(s.out);
  if (options.slurm) {
    write_slurm(s, exe);
    return 0;
  }
  if (options.fresh)
    for (const char* d : {"/runs", "/pooled"})
      if (fs::exists(s.out + d)) fs::remove_all(s.out + d);
  int failed = 0;
  if (!options.report_only) {
    Config base = load_config(s.config, s.set);
    std::string checkpoint = base.infer.checkpoint.empty() ? run_dir(base) + "/checkpoints/last.pt"
                                                           : base.infer.checkpoint;
    if (!fs::is_regular_file(checkpoint))
      throw InputError(fmt::format(
          "{}: no trained checkpoint for the sweep; run 'socialagent train --config {}' first",
          checkpoint, s.config));
    std::vector<TestSession> sessions = test_sessions(base);
    int index = 0;
    for (const SweepRun& r : s.runs) {
      ++index;
      if (!options.only.empty() && r.id != options.only) continue;
      log::info("sweep {}: run {}/{}: {}", s.name, index, s.runs.size(), r.id);
      failed += !execute_run(s, r, sessions, exe, checkpoint);
    }
    if (!options.only.empty()) return failed;
  }
  pool_seeds(s, exe);
  write_reports(s);
  return failed;
}

}  // namespace sa::exp
