// A control-scope sweep of three runs on a small model: killed mid-way, resumed without
// redoing the finished run, and re-run from scratch (the LLM cache kept) to the same
// report.csv, byte for byte; the Slurm script; the reports.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/config.h"
#include "data/dataset/preprocess.h"
#include "data/dataset/synthetic.h"
#include "eval/fgd.h"
#include "tests/test_utils.h"
#include "train/trainer.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

TEST(Sweep, ResumesAfterAKillAndReproducesItsReport) {
  test::TempDir dir;
  SyntheticOptions o;
  o.sessions = 4, o.seconds = 12, o.seed = 5;
  Config c;
  c.data.manifest = write_synthetic_corpus(dir / "corpus", o);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = 0, c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.model.hidden = 32, c.model.blocks = 1, c.model.heads = 2, c.model.ff_mult = 2;
  c.train.batch_size = 8, c.train.steps = 30, c.train.val_every = 0;
  c.eval.fgd_steps = 30, c.eval.bootstrap = 100;
  c.infer.ddim.steps = 6, c.infer.video = false;
  c.runtime.threads = 1;
  preprocess(c);
  Distributed dist;
  train_model(c, c.run.dir, {}, dist);
  eval::train_fgd_extractor(c);
  test::write_text(dir / "base.yaml", dump_config(c));
  test::write_text(dir / "tau.yaml",
                   "sweep:\n  name: tau\n  config: base.yaml\n  out: " + (dir / "sweep") +
                       "\n  set: [infer.video=false]\n  axes:\n    - key: infer.tau\n"
                       "      values: [1.0, 0.8, 0.5]\n");
  const std::string first = dir / "sweep/runs/infer.tau=1.0__seed=0/done.json";
  // Start the sweep in its own process group and kill the whole group once the first run
  // has finished (the second is then under way).
  pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    int fd = ::open((dir / "first.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    execl(SA_CLI_PATH, SA_CLI_PATH, "sweep", "--config", (dir / "tau.yaml").c_str(), nullptr);
    _exit(127);
  }
  setpgid(pid, pid);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!fs::exists(first) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(first)) << test::read_text(dir / "first.log");
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  const std::string first_done = test::read_text(first);
  const auto first_time = fs::last_write_time(first);
  EXPECT_FALSE(fs::exists(dir / "sweep/runs/infer.tau=0.5__seed=0/done.json"));
  // Resume: the finished run is skipped, the interrupted one redone, the last one run.
  auto r = test::run_shell(test::cli() + " sweep --config " + (dir / "tau.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("infer.tau=1.0__seed=0 finished earlier; skipped"), std::string::npos)
      << r.output;
  EXPECT_EQ(test::read_text(first), first_done);
  EXPECT_EQ(fs::last_write_time(first), first_time);
  for (const char* t : {"1.0", "0.8", "0.5"})
    EXPECT_TRUE(fs::exists(dir / ("sweep/runs/infer.tau=" + std::string(t) + "__seed=0/done.json")))
        << t;
  const std::string csv = test::read_text(dir / "sweep/report.csv");
  EXPECT_EQ(test::count_lines(csv), 4) << csv;
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "run,infer.tau,seed,clips,fgd,fgd_lo,fgd_hi,beat_align,beat_align_lo,beat_align_hi,fdd,fdd_"
      "lo,"
      "fdd_hi,dmss,dmss_lo,dmss_hi,div_k,div_k_lo,div_k_hi,div_kinetic,div_kinetic_lo,div_kinetic_"
      "hi,"
      "foot_skate,foot_skate_lo,foot_skate_hi,speed,speed_lo,speed_hi,"
      "accel,accel_lo,accel_hi,jerk,jerk_lo,jerk_hi,speed_ratio_to_real,accel_ratio_to_real,"
      "jerk_ratio_to_real,jerk_ratio_worst_session,worst_session,"
      "gaze_at_partner,gaze_at_partner_lo,gaze_at_partner_hi,nod_rate_per_min,nod_rate_per_min_"
      "lo,nod_rate_per_min_hi,nods_while_listening,nods_while_listening_lo,nods_while_listening_"
      "hi,listening_nod_rate_per_min,listening_nod_rate_per_min_lo,listening_nod_rate_per_min_hi,"
      "nod_recall,nod_recall_lo,nod_recall_hi,nod_recall_chance,nod_recall_chance_lo,"
      "nod_recall_chance_hi,phrase_end_recall,phrase_end_recall_lo,phrase_end_recall_hi,"
      "phrase_end_recall_chance,phrase_end_recall_chance_lo,phrase_end_recall_chance_hi,"
      "imitation,imitation_lo,imitation_hi,mirror_recall,mirror_recall_lo,mirror_recall_hi,"
      "mirror_recall_chance,mirror_recall_chance_lo,mirror_recall_chance_hi");
  EXPECT_NE(csv.find("\ninfer.tau=0.8__seed=0,0.8,0,"), std::string::npos) << csv;
  std::string md = test::read_text(dir / "sweep/report.md");
  EXPECT_NE(md.find("| infer.tau = 0.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("checkpoint sha256"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "sweep/plots/metrics.png"), 1000u);
  // From scratch (run folders deleted, caches kept): the same report.csv, byte for byte.
  r = test::run_shell(test::cli() + " sweep --fresh --config " + (dir / "tau.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::read_text(dir / "sweep/report.csv"), csv);
  // The Slurm alternative: one array task per run.
  r = test::run_shell(test::cli() + " sweep --slurm --config " + (dir / "tau.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string slurm = test::read_text(dir / "sweep/slurm.sh");
  EXPECT_NE(slurm.find("#SBATCH --array=0-2"), std::string::npos) << slurm;
  EXPECT_NE(slurm.find("--only"), std::string::npos);
  // An axis that changes training: the x0 runs train one model for both step counts (the
  // eps runs are the base config's model).
  test::write_text(dir / "pred.yaml",
                   "sweep:\n  name: pred\n  config: base.yaml\n  out: " + (dir / "pred") +
                       "\n  axes:\n    - key: diffusion.prediction\n      values: [eps, x0]\n"
                       "    - key: infer.ddim_steps\n      values: [4, 6]\n");
  r = test::run_shell(test::cli() + " sweep --config " + (dir / "pred.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int models = 0;
  for (const auto& e : fs::directory_iterator(dir / "pred/models")) models += e.is_directory();
  EXPECT_EQ(models, 1);
  auto checkpoint_of = [&](const std::string& run) {
    auto j = nlohmann::json::parse(test::read_text(dir / ("pred/runs/" + run + "/done.json")));
    return j["provenance"]["checkpoint"].get<std::string>();
  };
  const std::string x0 = checkpoint_of("diffusion.prediction=x0__infer.ddim_steps=4__seed=0");
  EXPECT_NE(x0.find("/pred/models/"), std::string::npos) << x0;
  EXPECT_EQ(checkpoint_of("diffusion.prediction=x0__infer.ddim_steps=6__seed=0"), x0);
  EXPECT_EQ(checkpoint_of("diffusion.prediction=eps__infer.ddim_steps=4__seed=0"),
            c.run.dir + "/checkpoints/last.pt");
  // Two seeds a variant: each variant's samplings pooled (evaluate --pool), each sampling there
  // scored as its run was alone, the clips theirs together; a sweep of one seed has no pooled
  // table.
  EXPECT_EQ(md.find("## Over the seeds"), std::string::npos) << md;
  test::write_text(dir / "seeds.yaml",
                   "sweep:\n  name: seeds\n  config: base.yaml\n  out: " + (dir / "seeds") +
                       "\n  set: [infer.video=false, agent.enabled=false]\n  seeds: [0, 1]\n"
                       "  axes:\n    - key: infer.ddim_steps\n      values: [4, 6]\n");
  r = test::run_shell(test::cli() + " sweep --config " + (dir / "seeds.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* steps : {"4", "6"}) {
    const std::string variant = std::string("infer.ddim_steps=") + steps;
    const auto pooled = nlohmann::json::parse(
        test::read_text(dir / ("seeds/pooled/" + variant + "/eval/metrics.json")))["systems"][1];
    const auto done =
        nlohmann::json::parse(test::read_text(dir / ("seeds/pooled/" + variant + "/done.json")));
    EXPECT_EQ(done["seeds"], nlohmann::json({0, 1}));
    ASSERT_EQ(pooled["samplings"].size(), 2u) << variant;
    int clips = 0;
    for (int seed : {0, 1}) {
      const auto run = nlohmann::json::parse(test::read_text(
          dir / ("seeds/runs/" + variant + "__seed=" + std::to_string(seed) + "/done.json")));
      clips += run["clips"].get<int>();
      EXPECT_NEAR(pooled["samplings"][seed]["fgd"].get<double>(),
                  run["metrics"]["fgd"]["value"].get<double>(), 1e-9)
          << variant << " seed " << seed;
    }
    EXPECT_EQ(pooled["clips"].get<int>(), clips) << variant;
    EXPECT_EQ(done["clips"].get<int>(), clips) << variant;
    EXPECT_EQ(done["metrics"]["fgd"]["value"], pooled["fgd"]["value"]) << variant;
  }
  const std::string seeds_md = test::read_text(dir / "seeds/report.md");
  EXPECT_NE(seeds_md.find("## Over the seeds"), std::string::npos) << seeds_md;
  EXPECT_NE(seeds_md.find("| infer.ddim_steps = 6 (seeds 0, 1) |"), std::string::npos) << seeds_md;
  // The report rebuilt: the pooled evaluations are not redone.
  const auto pooled_time = fs::last_write_time(dir / "seeds/pooled/infer.ddim_steps=4/done.json");
  r = test::run_shell(test::cli() + " sweep --report --config " + (dir / "seeds.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(fs::last_write_time(dir / "seeds/pooled/infer.ddim_steps=4/done.json"), pooled_time);
  // The paper's table: the generator alone and the director through the OpenAI-compatible
  // path, its replies scripted by the project's server on 127.0.0.1. Each row is what
  // `generate --split test` and `evaluate` give for the same settings, to the last digit.
  pid_t server = fork();
  if (server == 0) {
    int fd = ::open((dir / "server.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    const std::string script = std::string(SA_SOURCE_DIR) + "/scripts/llm_server.py",
                      replies =
                          std::string(SA_SOURCE_DIR) + "/experiments/llm_director_replies.json";
    execlp("python3", "python3", script.c_str(), "--replies", replies.c_str(), "--port-file",
           (dir / "port").c_str(), nullptr);
    _exit(127);
  }
  deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(dir / "port") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(dir / "port")) << test::read_text(dir / "server.log");
  const std::string port = test::read_text(dir / "port").substr(0, 5);
  test::write_text(dir / "paper.yaml",
                   "sweep:\n  name: paper\n  config: base.yaml\n  out: " + (dir / "paper") +
                       "\n  set: [infer.video=false]\n  axes:\n    - name: system\n"
                       "      variants:\n        generator: [agent.enabled=false]\n"
                       "        director (LLM): [agent.backend=openai, "
                       "\"agent.base_url=http://127.0.0.1:" +
                       std::to_string(std::stoi(port)) + "/v1\", agent.cache=false]\n");
  r = test::run_shell(test::cli() + " sweep --config " + (dir / "paper.yaml"));
  kill(server, SIGTERM);
  waitpid(server, nullptr, 0);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto done_of = [&](const std::string& run) {
    return nlohmann::json::parse(test::read_text(dir / ("paper/runs/" + run + "/done.json")));
  };
  const auto llm = done_of("system=director__LLM___seed=0");
  EXPECT_EQ(llm["provenance"]["llm_backend"], "openai");
  EXPECT_GT(llm["provenance"]["llm_calls"].get<long>(), 5);
  EXPECT_TRUE(llm["constraints"]["gaze"]["frames"].get<int64_t>() > 0) << llm.dump();
  r = test::run_shell(test::cli() + " generate --config " + (dir / "base.yaml") +
                      " --split test --no-agent --set infer.video=false --out " +
                      (dir / "by_hand/generator") + " && " + test::cli() + " evaluate --config " +
                      (dir / "base.yaml") + " --generated " + (dir / "by_hand/generator") +
                      " --out " + (dir / "by_hand/eval"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto by_hand =
      nlohmann::json::parse(test::read_text(dir / "by_hand/eval/metrics.json"))["systems"][1];
  const auto gen = done_of("system=generator__seed=0");
  for (const char* k : {"fgd", "beat_align", "jerk"})
    EXPECT_EQ(gen["metrics"][k]["value"].get<double>(), by_hand[k]["value"].get<double>()) << k;
  EXPECT_EQ(gen["interaction"]["gaze_at_partner"]["value"],
            by_hand["interaction"]["gaze_at_partner"]["value"]);
  const auto table = nlohmann::json::parse(test::read_text(dir / "paper/paper_table.json"));
  ASSERT_EQ(table["rows"].size(), 4u);  // real, unrelated pairs, the two runs
  EXPECT_EQ(table["rows"][0][0], "real");
  EXPECT_EQ(table["rows"][1][0], "real (unrelated pairs)");
  EXPECT_EQ(table["rows"][3][0], "director (LLM)");
  md = test::read_text(dir / "paper/report.md");
  EXPECT_NE(md.find("## The paper's comparison"), std::string::npos) << md;
  // A typo in an axis key fails before any work, naming the key.
  test::write_text(
      dir / "bad.yaml",
      "sweep:\n  config: base.yaml\n  axes:\n    - key: infer.taux\n      values: [1]\n");
  r = test::run_shell(test::cli() + " sweep --config " + (dir / "bad.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("infer.taux"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sa
