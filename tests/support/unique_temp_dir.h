#pragma once
// A test's own scratch folder: a fresh directory made by mkdtemp (UniqueTempDir removes it,
// with everything in it, when the object dies). Tests write only there, so `ctest -j` never races
// on a file.

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace mixme::test_support {

// A new empty folder <temp dir>/mixme_<prefix>_XXXXXX (the temp dir honours $TMPDIR), made by
// mkdtemp; the caller removes it.
inline std::filesystem::path make_unique_dir(const std::string& prefix) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("mixme_" + prefix + "_XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("mkdtemp failed for " + pattern);
  }
  return pattern;
}

class UniqueTempDir {
 public:
  // make_unique_dir(prefix), removed with the object.
  explicit UniqueTempDir(const std::string& prefix) : path_(make_unique_dir(prefix)) {}
  ~UniqueTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  UniqueTempDir(const UniqueTempDir&) = delete;
  UniqueTempDir& operator=(const UniqueTempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  // path() / name as a string.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace mixme::test_support
