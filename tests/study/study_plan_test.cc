// The study plan's correction and generalisation blocks, and its limits.
#include "mixme/study/study_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/common_test_names.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

TEST(StudyPlanCorrection, ParsesEpisodesPerRobotAndSelection) {
  const test_support::UniqueTempDir scratch("study_plan_correction");
  auto plan_with = [&](const std::string& extra) {
    const fs::path p = scratch.path() / "plan.yaml";
    std::ofstream(p) << "name: t\nrobots: [hopper, ant]\nseeds: 1\n" << extra;
    return read_study_plan(p.string());
  };
  const StudyPlan p = plan_with(
      "correction: {episodes: {default: 6, ant: 2}, max_step_share: 0.3}\n"
      "generalisation: {elites: 5, selection: spread}\n");
  ASSERT_TRUE(p.has_correction);
  EXPECT_EQ(p.correction.episodes_for("hopper"), 6);
  EXPECT_EQ(p.correction.episodes_for("ant"), 2);
  EXPECT_DOUBLE_EQ(p.correction.max_step_share, 0.3);
  EXPECT_TRUE(p.generalisation.spread);
  EXPECT_FALSE(plan_with("").has_correction);
  auto error_of = [&](const std::string& extra) -> std::string {
    try {
      plan_with(extra);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_THAT(error_of("correction: {episodes: 0}\n"), HasSubstr("1..10000"));
  EXPECT_THAT(error_of("correction: {episodes: {walker2d: 2}}\n"), HasSubstr("hopper, ant"));
  EXPECT_THAT(error_of("correction: {k: 2}\n"), HasSubstr("episodes"));
  EXPECT_THAT(error_of("generalisation: {selection: random}\n"), HasSubstr("top, spread"));
  EXPECT_THAT(error_of("generalisation: {elites: 0, selection: spread}\n"), HasSubstr("elites"));
}

TEST(StudyPlanLimits, SeedCountsAndFileSizesAreBounded) {
  // Issue 26: `seeds: 1000000000` once made `study status` run without end, and a config of
  // /dev/zero filled the memory.
  const test_support::UniqueTempDir scratch("study_plan_limits");
  const fs::path p = scratch.path() / "plan.yaml";
  std::ofstream(p) << "name: t\nrobots: [hopper]\nseeds: 1000000000\n";
  try {
    read_study_plan(p.string());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("valid: 1 .. 10000"));
  }
  ExperimentConfig cfg;
  EXPECT_THROW(apply_config_file("/dev/zero", &cfg), InputError);
}

}  // namespace
}  // namespace mixme
