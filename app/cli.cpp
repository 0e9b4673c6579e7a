#include "app/cli.h"

#include <c10/util/Exception.h>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>

#include "app/commands.h"
#include "core/errors.h"

namespace sa::app {
namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

void print_help() {
  std::string text =
      "socialagent: dyadic nonverbal behaviour generation (Social Agent, SIGGRAPH Asia 2025)\n\n"
      "usage: socialagent COMMAND [options]   (socialagent COMMAND --help for its options)\n\n"
      "commands:\n";
  for (const auto& c : commands()) text += fmt::format("  {:<12} {}\n", c.name, c.summary);
  std::fputs(text.c_str(), stdout);
}

int dispatch(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  std::string name = argv[1];
  for (const auto& c : commands()) {
    if (name == c.name) return c.run(Words(argv + 2, argv + argc));
  }
  throw UsageError(fmt::format("unknown command '{}' (see socialagent --help)", name));
}

}  // namespace

int run_cli(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", first_line(e.what()).c_str());
    return 2;
  } catch (const c10::Error& e) {
    std::fprintf(stderr, "internal error: %s\n", first_line(e.what_without_backtrace()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", first_line(e.what()).c_str());
    return 1;
  } catch (...) {
    std::fputs("internal error: unknown exception\n", stderr);
    return 1;
  }
}

}  // namespace sa::app
