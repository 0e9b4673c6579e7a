// A word-level transcript JSON, then what the director asks of it.
#include "agent/transcript.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sa::fuzz::write_input(data, size, ".json");
  return sa::fuzz::run([&] {
    sa::Transcript t = sa::read_transcript(path);
    (void)sa::transcript_text(t, 0, 10);
    (void)sa::find_trigger(t, "so", 0, 10);
    (void)t.talk_time(0, 10);
  });
}
