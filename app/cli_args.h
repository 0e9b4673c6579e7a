// A small command-line parser for the subcommands: --name value, --flag, repeated options
// and positionals, with one-line usage errors.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace sa::app {

struct OptionSpec {
  std::string name;  // without the leading dashes
  bool takes_value = true;
  bool repeatable = false;
  std::string help;
};

class Args {
 public:
  // Parses `argv` (the words after the subcommand); throws UsageError naming the bad word.
  Args(const std::vector<std::string>& argv, std::vector<OptionSpec> specs,
       std::vector<std::string> positional_names, const std::string& command);

  bool has(const std::string& name) const;
  // The value of an option given once; `fallback` when absent.
  std::string get(const std::string& name, const std::string& fallback = "") const;
  // The value, or a UsageError naming the option when absent.
  std::string require(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help() const { return help_; }
  // "usage: socialagent CMD ..." with one line per option.
  std::string usage() const;
  // With --help: prints `what` (the command's one-paragraph description) and the usage on
  // stdout and returns true (the command returns 0); else false.
  bool print_help(const std::string& what) const;

 private:
  std::vector<OptionSpec> specs_;
  std::vector<std::string> positional_names_;
  std::string command_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

// A frame rate option's value in (0, 1000]; UsageError naming `command` and the option otherwise.
double rate_option(const Args& args, const std::string& name, const std::string& command);

// An integer option's value in [lo, hi] (`fallback` when absent); UsageError naming `command`,
// the option and the text otherwise.
int int_option(const Args& args, const std::string& name, const std::string& command, int lo,
               int hi, int fallback);

// The options every config-driven command takes: --config FILE and --set key=value.
std::vector<OptionSpec> config_options();

}  // namespace sa::app
