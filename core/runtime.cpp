#include "core/runtime.h"

#include <ATen/Context.h>
#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <torch/cuda.h>
#include <nlohmann/json.hpp>

#include <malloc.h>
#include <sched.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"

namespace sa {

std::mt19937_64& project_rng() {
  static std::mt19937_64 rng(0);
  return rng;
}

void tune_allocator() {
#ifdef M_MMAP_THRESHOLD
  // glibc hands blocks above its mmap threshold straight back to the kernel, so every training
  // step faulted its activations in again (16% of a step in the kernel, perf): blocks up to
  // 32 MiB are kept in the heap, and the heap's top is neither trimmed nor grown page by page.
  // Measured on the quickstart's training: 3.5 -> 5.5-6.7 steps/s.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
}

int available_threads() {
  if (const char* env = std::getenv("OMP_NUM_THREADS"); env && *env) {
    // OpenMP's own syntax allows a list ("4,2": per nesting level); its first entry counts.
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && n > 0 && n <= 4096) return static_cast<int>(n);
  }
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof(mask), &mask) == 0) {
    const int n = CPU_COUNT(&mask);
    if (n > 0) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

RuntimeInfo apply_runtime(const RuntimeConfig& config) {
  RuntimeInfo info;
  tune_allocator();
  log::set_level(config.log_level);
  info.threads = config.threads > 0 ? config.threads : available_threads();
  at::set_num_threads(info.threads);
  info.seed = config.seed;
  at::manual_seed(static_cast<uint64_t>(config.seed));
  project_rng().seed(static_cast<uint64_t>(config.seed));
  bool have_cuda = torch::cuda::is_available();
  if (config.device == "cuda" && !have_cuda) {
    throw InputError("runtime.device: 'cuda' asked for, but no CUDA device is available");
  }
  info.cuda = config.device == "cuda" || (config.device == "auto" && have_cuda);
  if (info.cuda) torch::cuda::manual_seed_all(static_cast<uint64_t>(config.seed));
  log::debug("runtime: {} threads, device {}, seed {}", info.threads, info.cuda ? "cuda" : "cpu",
             info.seed);
  return info;
}

namespace {

std::string run_command(const std::string& cmd) {
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return out;
  char buf[256];
  while (fgets(buf, sizeof(buf), pipe)) out += buf;
  if (pclose(pipe) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

}  // namespace

std::string git_commit() {
  std::string git = "git -C '" SA_SOURCE_DIR "' ";
  std::string commit = run_command(git + "rev-parse HEAD 2>/dev/null");
  if (commit.empty()) return "";
  std::string dirty = run_command(git + "status --porcelain --untracked-files=no 2>/dev/null");
  return dirty.empty() ? commit : commit + "-dirty";
}

std::string prepare_run_dir(const Config& config, const std::string& command_line) {
  std::string dir = run_dir(config);
  std::string yaml = dump_config(config);
  write_file_atomic(dir + "/config.yaml", yaml);
  nlohmann::json prov = {{"git_commit", git_commit()},
                         {"config_sha256", sha256_hex(yaml)},
                         {"config_source", config.source_file},
                         {"command", command_line}};
  write_file_atomic(dir + "/provenance.json", prov.dump(2) + "\n");
  return dir;
}

}  // namespace sa
