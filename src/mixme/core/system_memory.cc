#include "mixme/core/system_memory.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

namespace mixme {
namespace {

std::optional<std::uint64_t> read_cgroup_limit() {
  for (const char* path :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") continue;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (end && *end == '\0' && v > 0) return v;
  }
  return std::nullopt;
}

}  // namespace

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::optional<std::uint64_t> machine_memory() {
  std::optional<std::uint64_t> memory;
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_size > 0) {
    memory =
        saturating_mul(static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(page_size));
  }
  if (auto cgroup = read_cgroup_limit(); cgroup && (!memory || *cgroup < *memory)) memory = cgroup;
  return memory;
}

}  // namespace mixme
