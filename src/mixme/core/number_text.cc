#include "mixme/core/number_text.h"

#include <charconv>

namespace mixme {

std::string shortest_text(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, ptr);
}

}  // namespace mixme
