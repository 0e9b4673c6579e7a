// The process-wide runtime: LibTorch threads, the device, and the seeds of every RNG.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "core/config.h"

namespace c10 {
struct Device;
}

namespace sa {

struct RuntimeInfo {
  int threads = 1;
  bool cuda = false;  // true when the chosen device is CUDA
  int64_t seed = 0;
};

// Keeps freed tensor memory in the process (glibc malloc) instead of returning it to the kernel
// after every step. Called by apply_runtime; benches call it themselves.
void tune_allocator();

// The intra-op threads runtime.threads = 0 means: OMP_NUM_THREADS when it is set (its first
// entry), else the CPUs in this process's affinity mask (taskset, cgroups' cpusets), else the
// machine's cores.
int available_threads();

// Applies runtime.threads (0 = available_threads()), seeds torch and the project's RNG with
// runtime.seed, and picks the device (auto: CUDA when available). Throws InputError when
// `cuda` is asked for and none is there.
RuntimeInfo apply_runtime(const RuntimeConfig& config);

// The project's own RNG for non-torch randomness (data splits, condition dropout draws...).
std::mt19937_64& project_rng();

// Writes <run_dir>/config.yaml (the resolved config) and <run_dir>/provenance.json (git
// commit, config hash, command line), creating the directory. Returns the run directory.
std::string prepare_run_dir(const Config& config, const std::string& command_line);

// The git commit of the source tree (with "-dirty" when it has changes), or "" outside git.
std::string git_commit();

}  // namespace sa
