// The dataset manifest reader (paths resolve next to the manifest, in the temporary folder).
#include "data/dataset/manifest.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sa::fuzz::write_input(data, size, ".yaml");
  return sa::fuzz::run([&] { (void)sa::read_manifest(path); });
}
