#include "mixme/core/error.h"

namespace mixme {

std::string join_choices(const std::vector<std::string>& choices) {
  std::string out;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (i) out += ", ";
    out += choices[i];
  }
  return out;
}

void fail_unknown(const std::string& what, const std::string& name,
                  const std::vector<std::string>& valid) {
  throw InputError("unknown " + what + " '" + name + "' (valid: " + join_choices(valid) + ")");
}

}  // namespace mixme
