// A Retry-After header value: seconds, an HTTP date, or garbage (-1).
#include <cmath>
#include <cstdlib>
#include <string>

#include "agent/http.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const double s =
      sa::agent::parse_retry_after(std::string(reinterpret_cast<const char*>(data), size));
  // A wait is -1 (none) or seconds within [0, kMaxRetryAfterS].
  if (!(s == -1 || (s >= 0 && s <= sa::agent::kMaxRetryAfterS))) std::abort();
  return 0;
}
