#include "mixme/core/text_file.h"

#include <fstream>
#include <iterator>

#include "mixme/core/error.h"

namespace mixme {

std::string read_text_file(const std::string& path, const std::string& what,
                           std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " cannot be read");
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof(buffer));
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) {
      throw InputError(what + " holds more than " + std::to_string(max_bytes >> 20) +
                       " MiB; a config or plan is a small YAML file");
    }
    text.append(buffer, got);
  }
  if (in.bad()) throw InputError(what + " cannot be read");
  return text;
}

std::optional<std::string> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return text;
}

std::string read_own_file_or_empty(const std::string& path) {
  return read_whole_file(path).value_or(std::string());
}

}  // namespace mixme
