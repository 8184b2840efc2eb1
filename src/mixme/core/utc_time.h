#pragma once
// The current time in UTC as text: run ids, log lines, lock holders, study summaries.

#include <string>

namespace mixme {

inline constexpr const char* kIsoUtcFormat = "%Y-%m-%dT%H:%M:%SZ";  // 2026-01-31T12:00:00Z

// Now in UTC, formatted by strftime's `format` (at most 63 characters of output).
std::string utc_timestamp(const char* format = kIsoUtcFormat);

}  // namespace mixme
