#pragma once
// What a user is told: the message of the InputError a call throws, for asserting on it.

#include <functional>
#include <string>

#include "mixme/core/error.h"

namespace mixme::test_support {

// The message of the InputError f() throws, or "(no InputError)" if it returns normally (any
// other exception passes through, failing the test).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace mixme::test_support
