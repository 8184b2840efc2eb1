#include "mixme/robots/model_path.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "mixme/core/error.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

// Directory of the running executable, or empty if /proc/self/exe cannot be read.
fs::path exe_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

std::string find_model_file(const std::string& file) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MIXME_MODELS"); env && *env) {
    candidates.push_back(fs::path(env) / file);
  }
  if (const fs::path dir = exe_dir(); !dir.empty()) {
    candidates.push_back(dir / ".." / "share" / "mixme" / "models" / file);
    candidates.push_back(dir / ".." / "models" / file);
  }
  candidates.push_back(fs::path(MIXME_SOURCE_DIR) / "models" / file);

  std::string searched;
  for (const fs::path& candidate : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec))
      return fs::absolute(candidate).lexically_normal().string();
    if (!searched.empty()) searched += ", ";
    searched += candidate.lexically_normal().string();
  }
  throw InputError("model file '" + file + "' not found (searched: " + searched +
                   "; set MIXME_MODELS to the models folder)");
}

}  // namespace mixme
