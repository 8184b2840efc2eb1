#pragma once
// The whole text of a file a test reads back (a run's metrics.csv, a written plan or report).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mixme::test_support {

// The bytes of a file ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mixme::test_support
