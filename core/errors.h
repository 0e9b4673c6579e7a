// Error types that reach the user as one line on stderr (see app/cli.cpp for exit codes).
#pragma once

#include <stdexcept>
#include <string>

namespace sa {

// Bad input from the user: a file, a key, a value. Exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A config key with a wrong type, an unknown name or an out-of-range value. Exit code 2.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Wrong command-line usage. Exit code 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace sa
