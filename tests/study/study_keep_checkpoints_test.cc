// The plan key keep_checkpoints: false deletes a recorded unit's checkpoint.h5 from its run
// folder (after the unit is recorded and reported), and only then; anything else is refused.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/study/study.h"
#include "mixme/study/study_plan.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr const char* kTinySpread =
    "name: keep\nrobots: [simple_spread]\nmethods: [mixme]\nseeds: 1\n"
    "set: {agents: 3, iterations: 2, batch_size: 8, archive: {cells: 16, cvt_samples: 500},\n"
    "      policy.hidden: [8], threads: 1}\n";

fs::path write_plan(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / "plan.yaml";
  std::ofstream(p) << text;
  return p;
}

// Runs the plan with `extra` appended; returns the unit's run folder.
fs::path run_plan(const fs::path& dir, const std::string& extra, std::vector<std::string>* seen) {
  const StudyPlan plan = read_study_plan(write_plan(dir, kTinySpread + extra).string());
  StudyOptions o;
  o.results_dir = (dir / "results").string();
  o.runs_dir = (dir / "runs").string();
  o.quiet = true;
  const fs::path run = dir / "runs" / "simple_spread" / "mixme" / "seed1";
  // When the unit is recorded (and committed, in `mixme study run --commit`), the checkpoint
  // is still there.
  o.on_recorded = [&](const StudyUnit& u, const std::string&) {
    seen->push_back(u.id() + (fs::exists(run / "checkpoint.h5") ? ": checkpoint" : ": none"));
  };
  const StudyResult r = run_study(plan, o);
  EXPECT_EQ(r.recorded_now, 1u);
  EXPECT_TRUE(
      fs::is_regular_file(dir / "results" / "simple_spread" / "mixme" / "seed1" / "summary.json"));
  return run;
}

TEST(StudyKeepCheckpoints, FalseDeletesARecordedUnitsCheckpointAfterRecordingIt) {
  const test_support::UniqueTempDir scratch("study_keep_checkpoints");
  std::vector<std::string> seen;
  const fs::path kept = run_plan(scratch.path() / "kept", "", &seen);
  EXPECT_TRUE(fs::is_regular_file(kept / "checkpoint.h5"));  // the default keeps it
  const fs::path dropped = run_plan(scratch.path() / "dropped", "keep_checkpoints: false\n", &seen);
  EXPECT_FALSE(fs::exists(dropped / "checkpoint.h5"));
  EXPECT_TRUE(fs::is_regular_file(dropped / "metrics.csv"));  // the rest of the run folder stays
  EXPECT_EQ(seen, std::vector<std::string>({"simple_spread/mixme/seed1: checkpoint",
                                            "simple_spread/mixme/seed1: checkpoint"}));
}

TEST(StudyKeepCheckpoints, OnlyTrueOrFalse) {
  const test_support::UniqueTempDir scratch("study_keep_checkpoints_bad");
  try {
    read_study_plan(
        write_plan(scratch.path(), std::string(kTinySpread) + "keep_checkpoints: some\n").string());
    ADD_FAILURE() << "keep_checkpoints: some";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("keep_checkpoints must be true or false"));
  }
  EXPECT_FALSE(read_study_plan(write_plan(scratch.path(),
                                          std::string(kTinySpread) + "keep_checkpoints: false\n")
                                   .string())
                   .keep_checkpoints);
}

}  // namespace
}  // namespace mixme
