#include "mixme/study/study_commit.h"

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
  // The plan's copy and its unit list (units.json, the report's input) go with the unit.
  for (const fs::path& extra : {plan_copy, plan_copy.parent_path() / "units.json"}) {
    if (!fs::exists(extra)) continue;
    add.push_back(fs::absolute(extra).string());
    commit.push_back(fs::absolute(extra).string());
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    if (attempt > 0) usleep(250000);  // git's index may be locked by a side-by-side commit
    if (run_process(add).status == 0 && run_process(commit).status == 0) return true;
  }
  return false;
}

}  // namespace mixme
