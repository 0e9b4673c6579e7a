#include "app/cli_args.h"

#include <fmt/format.h>
#include <cstdio>

#include <cstdlib>

#include "core/errors.h"

namespace sa::app {

Args::Args(const std::vector<std::string>& argv, std::vector<OptionSpec> specs,
           std::vector<std::string> positional_names, const std::string& command)
    : specs_(std::move(specs)), positional_names_(std::move(positional_names)), command_(command) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& word = argv[i];
    if (word == "--help" || word == "-h") {
      help_ = true;
      continue;
    }
    if (word.rfind("--", 0) != 0 || word.size() == 2) {
      positionals_.push_back(word);
      continue;
    }
    std::string name = word.substr(2), value;
    bool inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs_) {
      if (s.name == name) spec = &s;
    }
    if (!spec)
      throw UsageError(fmt::format("{}: unknown option '--{}' (see --help)", command_, name));
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= argv.size()) {
        throw UsageError(fmt::format("{}: option '--{}' needs a value", command_, name));
      }
      value = argv[++i];
    }
    if (!spec->takes_value && inline_value) {
      throw UsageError(fmt::format("{}: option '--{}' takes no value", command_, name));
    }
    auto& slot = values_[name];
    if (!slot.empty() && !spec->repeatable) {
      throw UsageError(fmt::format("{}: option '--{}' given twice", command_, name));
    }
    slot.push_back(value);
  }
  if (!help_ && positionals_.size() != positional_names_.size()) {
    throw UsageError(fmt::format("{}: expected {} argument(s), got {} (see --help)", command_,
                                 positional_names_.size(), positionals_.size()));
  }
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.back();
}

std::string Args::require(const std::string& name) const {
  if (!has(name)) throw UsageError(fmt::format("{}: option '--{}' is required", command_, name));
  return get(name);
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

bool Args::print_help(const std::string& what) const {
  if (!help_) return false;
  std::fputs((what + usage()).c_str(), stdout);
  return true;
}

std::string Args::usage() const {
  std::string line = "usage: socialagent " + command_;
  for (const auto& p : positional_names_) line += " " + p;
  if (!specs_.empty()) line += " [options]";
  line += "\n";
  for (const auto& s : specs_) {
    std::string flag = "--" + s.name + (s.takes_value ? " VALUE" : "");
    line += fmt::format("  {:<24} {}{}\n", flag, s.help, s.repeatable ? " (repeatable)" : "");
  }
  return line;
}

double rate_option(const Args& args, const std::string& name, const std::string& command) {
  char* end = nullptr;
  const std::string text = args.get(name);  // strtod's `end` points into it
  const double fps = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !(fps > 0) || fps > 1000)
    throw UsageError(
        fmt::format("{}: --{}: expected a rate in (0, 1000], got '{}'", command, name, text));
  return fps;
}

int int_option(const Args& args, const std::string& name, const std::string& command, int lo,
               int hi, int fallback) {
  if (!args.has(name)) return fallback;
  const std::string text = args.get(name);
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi)
    throw UsageError(fmt::format("{}: --{}: expected an integer in [{}, {}], got '{}'", command,
                                 name, lo, hi, text));
  return static_cast<int>(v);
}

std::vector<OptionSpec> config_options() {
  return {{"config", true, false, "YAML config file (with base: inheritance)"},
          {"set", true, true, "override a config key, e.g. --set train.lr=2e-4"}};
}

}  // namespace sa::app
