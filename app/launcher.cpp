// `socialagent`: answers what needs no model libraries itself and hands everything else to
// socialagent-torch, the same commands linked with LibTorch, beside it in the same folder.
//
// - `bvh info` runs here: loading LibTorch alone takes about 1 s, longer than parsing a 60 MB
//   BVH file (docs/performance.md "Benchmarks").
// - Before the hand-over it sets OMP_WAIT_POLICY=PASSIVE unless the environment already says
//   otherwise: OpenMP threads that spin while they wait made `generate` 27x slower beside one
//   other LibTorch job on two cores (0.27 -> 7.2 s a round); passive waits keep it at 0.48 s
//   there and cost 0.27 -> 0.33 s alone (docs/performance.md "Threads"). libgomp reads the variable
//   once, while it loads, which is why it is set before LibTorch's process starts.
// - `stream` instead waits with short spins (GOMP_SPINCOUNT=20000, a few tens of microseconds,
//   then sleep), unless the environment says how to wait: its rounds run in bursts between
//   idle gaps, and there a fully passive wait doubled the network's time (0.148 s a round as
//   fast as it goes, 0.285 s at real-time pace; 0.224 s with the short spins), while between
//   rounds the threads still sleep (docs/performance.md "Threads").
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/bvh_info.h"
#include "core/errors.h"

namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// The folder of this executable (/proc/self/exe), with its trailing slash.
std::string own_folder(const char* argv0) {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  std::string self = n > 0 ? std::string(path, static_cast<size_t>(n)) : std::string(argv0);
  const size_t slash = self.rfind('/');
  return slash == std::string::npos ? std::string("./") : self.substr(0, slash + 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "bvh") == 0 && std::strcmp(argv[2], "info") == 0) {
    try {
      return sa::app::bvh_info(sa::app::Words(argv + 3, argv + argc));
    } catch (const sa::InputError& e) {
      std::fprintf(stderr, "error: %s\n", first_line(e.what()).c_str());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "internal error: %s\n", first_line(e.what()).c_str());
      return 1;
    }
  }
  const bool stream = argc >= 2 && std::strcmp(argv[1], "stream") == 0;
  if (stream && !getenv("OMP_WAIT_POLICY") && !getenv("GOMP_SPINCOUNT"))
    setenv("GOMP_SPINCOUNT", "20000", 1);
  else
    setenv("OMP_WAIT_POLICY", "PASSIVE", /*overwrite=*/0);
  const std::string torch_cli = own_folder(argv[0]) + "socialagent-torch";
  execv(torch_cli.c_str(), argv);
  std::fprintf(stderr, "internal error: cannot start %s: %s\n", torch_cli.c_str(),
               std::strerror(errno));
  return 1;
}
