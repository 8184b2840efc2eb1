#include "mixme/experiment/study_commit.h"

#include <unistd.h>

#include <filesystem>
#include <vector>

#include "mixme/core/process.h"

namespace mixme {

namespace fs = std::filesystem;

bool commit_study_unit(const std::string& plan_name, const std::string& unit_id,
                       const std::string& dir) {
  const std::string message = "results: " + plan_name + " " + unit_id;
  const fs::path plan_copy = fs::path(dir).parent_path().parent_path().parent_path() / "plan.yaml";
  std::vector<std::string> add = {"git", "-C", dir, "add", "--", "."};
  std::vector<std::string> commit = {"git", "-C", dir, "commit", "-q", "-m", message, "--", "."};
  if (fs::exists(plan_copy)) {
    add.push_back(fs::absolute(plan_copy).string());
    commit.push_back(fs::absolute(plan_copy).string());
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    if (attempt > 0) usleep(250000);  // git's index may be locked by a side-by-side commit
    if (run_process(add).status == 0 && run_process(commit).status == 0) return true;
  }
  return false;
}

}  // namespace mixme
