#pragma once
// Errors a user can act on: each message names the offending field or value and, where a
// choice was expected, lists the valid choices.

#include <stdexcept>
#include <string>
#include <vector>

namespace mixme {

// Bad input from the user (config value, name, file). The CLI prints what() and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Joins choices as "a, b, c" for messages such as "unknown robot 'x' (valid: a, b, c)".
std::string join_choices(const std::vector<std::string>& choices);

// Throws InputError "unknown <what> '<name>' (valid: ...)".
[[noreturn]] void fail_unknown(const std::string& what, const std::string& name,
                               const std::vector<std::string>& valid);

}  // namespace mixme
