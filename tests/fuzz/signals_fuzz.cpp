// A signals file (`generate --signals`).
#include "scene/signals.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sa::fuzz::write_input(data, size, ".json");
  return sa::fuzz::run([&] { (void)sa::read_signals(path); });
}
