#include "mixme/core/utc_time.h"

#include <ctime>

namespace mixme {

std::string utc_timestamp(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[64];
  const std::size_t n = std::strftime(stamp, sizeof(stamp), format, &utc);
  return std::string(stamp, n);
}

}  // namespace mixme
