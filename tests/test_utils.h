// Shared helpers for the test suites: temporary directories, files, running the CLI.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace sa::test {

// Whether a package that scripts/setup.sh installs must be there: SA_REQUIRE_SETUP=1 (.ci/run
// sets it), so a broken set-up fails in CI instead of passing as skipped tests.
inline bool setup_required() {
  const char* v = std::getenv("SA_REQUIRE_SETUP");
  return v && std::string(v) == "1";
}

// A fresh directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "sa_test_XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command, capturing its output (standard error too: a redirection of standard
// output in `command` must not be to /dev/null alone, or "2>&1" sends the errors there) and exit
// code.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// The built `socialagent` executable (path set by CMake).
inline std::string cli() { return SA_CLI_PATH; }

// The shared fixtures folder (../shared/fixtures from the project root).
inline std::string shared_fixture(const std::string& name) {
  return std::string(SA_SHARED_FIXTURES) + "/" + name;
}

// Whether the browser tests can run: Debian's chromium, node, and puppeteer-core in
// experiments/viewer/node_modules (scripts/setup.sh installs them).
inline bool have_browser() {
  return std::filesystem::exists("/usr/bin/chromium") &&
         std::filesystem::exists(std::string(SA_SOURCE_DIR) +
                                 "/experiments/viewer/node_modules/puppeteer-core") &&
         run_shell("node --version").exit_code == 0;
}

// Counts the lines of a string (a trailing newline ends the last line).
inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

}  // namespace sa::test

// A test that needs a package scripts/setup.sh installs (numpy, h5py, protoc, espeak-ng,
// chromium, torchaudio): skipped with `why` on a machine without it; a failure naming it under
// SA_REQUIRE_SETUP=1. Tests that need ../shared's fixtures skip as before (a user's clone has
// none).
#define SA_SKIP_WITHOUT_SETUP(why)                                                          \
  do {                                                                                      \
    if (::sa::test::setup_required())                                                       \
      FAIL() << "the set-up is incomplete (SA_REQUIRE_SETUP=1, scripts/setup.sh): " << why; \
    GTEST_SKIP() << why;                                                                    \
  } while (0)

// A browser test without chromium, node or puppeteer-core (test::have_browser): skipped as
// above, `what` (a string literal: "the live page's test") named in the reason.
#define SA_SKIP_WITHOUT_BROWSER(what)                                \
  do {                                                               \
    if (!::sa::test::have_browser())                                 \
      SA_SKIP_WITHOUT_SETUP(                                         \
          "no chromium, node or experiments/viewer/node_modules "    \
          "(scripts/setup.sh installs them): " what " did not run"); \
  } while (0)
