// What every fuzz target shares: the input written to a file for the readers that take a path,
// and the rule that decides a finding. A front door may refuse any input with the project's
// InputError (the CLI prints one line and exits 2); any other exception is what the CLI calls an
// "internal error", so it aborts the run like a crash does.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "core/errors.h"

namespace sa::fuzz {

// A file holding `data`, one per process and extension (libFuzzer runs one input at a time).
inline std::string write_input(const uint8_t* data, size_t size, const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  std::string path =
      std::string(dir && *dir ? dir : "/tmp") + "/sa_fuzz_" + std::to_string(getpid()) + ext;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
  return path;
}

// Runs `f`; InputError is an accepted answer, anything else aborts with its message.
template <typename F>
int run(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace sa::fuzz
