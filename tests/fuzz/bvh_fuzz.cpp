// The BVH parser and its conversion to Motion (what `bvh info` and `preprocess` do first).
#include <string_view>

#include "data/motion/bvh.h"
#include "data/motion/motion.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return sa::fuzz::run([&] {
    sa::Bvh bvh =
        sa::parse_bvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
    sa::Motion m = sa::bvh_to_motion(bvh);
    if (m.frames > 0) (void)sa::world_positions(sa::slice_motion(m, 0, 1));
  });
}
