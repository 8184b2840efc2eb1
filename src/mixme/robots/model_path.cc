#include "mixme/robots/model_path.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/process.h"

namespace mixme {

namespace fs = std::filesystem;

std::string find_model_file(const std::string& file) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MIXME_MODELS"); env && *env) {
    candidates.push_back(fs::path(env) / file);
  }
  if (const fs::path dir = executable_path().parent_path(); !dir.empty()) {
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
