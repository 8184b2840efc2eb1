// main() of every gtest program: before any test runs, points $TMPDIR, $TEST_TMPDIR (gtest's
// TempDir()) and $MIXME_CACHE_DIR (the CVT centroid cache) at a fresh folder of this process,
// so concurrent test processes (ctest -j) share no file and nothing is written to $HOME.
// The folder is removed when the tests end.

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "gtest/gtest.h"

int main(int argc, char** argv) {
  std::string pattern = (std::filesystem::temp_directory_path() / "mixme_test_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) return 3;
  const std::filesystem::path root = pattern;
  const std::filesystem::path cache = root / "cvt_cache";
  ::setenv("TMPDIR", root.c_str(), 1);
  ::setenv("TEST_TMPDIR", (root.string() + "/").c_str(), 1);
  ::setenv("MIXME_CACHE_DIR", cache.c_str(), 1);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::error_code ec;
  std::filesystem::remove_all(root, ec);
  return result;
}
