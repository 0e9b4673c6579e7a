// A motion states CSV, resampled from 120 fps onto 90 frames at 30 fps.
#include "data/motion/motion_state.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sa::fuzz::write_input(data, size, ".csv");
  return sa::fuzz::run([&] { (void)sa::read_states_csv(path, 120.0, 90, 30.0); });
}
