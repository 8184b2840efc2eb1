#include "mixme/study/study_commit.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/unique_temp_dir.h"
#include "mixme/core/process.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// git's answer to args in repo (stderr captured, so it stays quiet).
std::string git(const fs::path& repo, const std::string& args) {
  const fs::path out = repo.parent_path() / "git.out";
  const ProcessResult r = run_process(
      {"sh", "-c", "git -C '" + repo.string() + "' " + args + " > '" + out.string() + "'"}, true);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  std::ifstream in(out);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(StudyCommit, CommitsTheUnitFolderAndThePlanCopyOnly) {
  const test_support::UniqueTempDir scratch("study_commit_test");
  const fs::path repo = scratch.path() / "repo";
  fs::create_directories(repo);
  git(repo, "init -q");
  git(repo, "config user.name mixme-test");
  git(repo, "config user.email test@example.invalid");
  const fs::path unit = repo / "results" / "tiny" / "hopper" / "mixme" / "seed1";
  write(unit / "summary.json", "{}\n");
  write(unit / "metrics.csv", "iteration\n0\n");
  write(repo / "results" / "tiny" / "plan.yaml", "name: tiny\n");
  write(repo / "results" / "tiny" / "walker2d" / "naive" / "seed1" / "summary.json", "{}\n");
  write(repo / "notes.txt", "not a result\n");

  ASSERT_TRUE(commit_study_unit("tiny", "hopper/mixme/seed1", unit.string()));
  EXPECT_EQ(git(repo, "log --format=%s"), "results: tiny hopper/mixme/seed1\n");
  EXPECT_EQ(git(repo, "show --name-only --format="),
            "results/tiny/hopper/mixme/seed1/metrics.csv\n"
            "results/tiny/hopper/mixme/seed1/summary.json\n"
            "results/tiny/plan.yaml\n");
  // The other unit and the unrelated file stay untracked.
  EXPECT_EQ(git(repo, "status --porcelain --untracked-files=all"),
            "?? notes.txt\n?? results/tiny/walker2d/naive/seed1/summary.json\n");
}

}  // namespace
}  // namespace mixme
