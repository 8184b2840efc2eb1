#pragma once
// Reading a user's text file (a config, a study plan) whole, with a size cap: a path such as
// /dev/zero or a huge file is refused with an InputError instead of filling the memory.

#include <cstddef>
#include <optional>
#include <string>

namespace mixme {

// 16 MiB: far above any config or plan.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;

// The bytes of the file at path (a regular file, a pipe or a device), at most max_bytes.
// Throws InputError naming `what` (e.g. "config file 'x.yaml'") if it cannot be opened or read
// or holds more than max_bytes.
std::string read_text_file(const std::string& path, const std::string& what,
                           std::size_t max_bytes = kMaxTextFileBytes);

// The bytes of the file at path; nullopt when it cannot be opened or read to the end.
std::optional<std::string> read_whole_file(const std::string& path);

// The bytes of a file the program wrote itself (a run folder's metrics.csv, summary.json):
// "" when it is missing or unreadable.
std::string read_own_file_or_empty(const std::string& path);

}  // namespace mixme
