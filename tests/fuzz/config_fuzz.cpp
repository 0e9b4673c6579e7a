// The YAML config loader: the input's first line is one `--set` override, the rest the file.
#include <string>

#include "core/config.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  size_t nl = text.find('\n');
  std::string override_text = nl == std::string::npos ? "" : text.substr(0, nl);
  std::string yaml = nl == std::string::npos ? text : text.substr(nl + 1);
  const std::string path =
      sa::fuzz::write_input(reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size(), ".yaml");
  return sa::fuzz::run([&] {
    std::vector<std::string> overrides;
    if (!override_text.empty()) overrides.push_back(override_text);
    sa::Config c = sa::load_config(path, overrides);
    (void)sa::dump_config(c);
  });
}
