// results/<plan>/units.json (study_units.h): what the study report reads instead of the plan.
#include "mixme/study/study_units.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/common_test_names.h"
#include "../support/read_text.h"
#include "../support/unique_temp_dir.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

class StudyUnitsTest : public ::testing::Test {
 protected:
  test_support::UniqueTempDir tmp_{"study-units"};
  const fs::path dir_ = tmp_.path();
};

constexpr const char* kPlan =
    "# a comment the report quotes\n"
    "name: t\ndescription: two robots\nrobots: [hopper, walker2d]\nmethods: [naive, mixme]\n"
    "seeds: 2\n"
    "set: {iterations: 5, iso_sigma: 0.125}\n"
    "budget: {hopper: {batch_size: 16, archive.cells: 64}}\n"
    "variants:\n  a2: {partition: 2x2}\n  a3: {policy.hidden: [8, 8]}\n"
    "generalisation:\n  perturbations: [gravity, leg]\n  multipliers: {gravity: [0.5, 1.0]}\n"
    "  episodes: 3\n";

TEST_F(StudyUnitsTest, ListsTheUnitsSeedMajorWithThePlanAsWritten) {
  const fs::path plan_path = dir_ / "plan.yaml";
  std::ofstream(plan_path) << kPlan;
  const StudyPlan plan = read_study_plan(plan_path.string());
  const fs::path results = dir_ / "results" / "t";
  EXPECT_EQ(write_study_units(plan, results.string()), (results / "units.json").string());
  const auto j = nlohmann::json::parse(read_text(results / "units.json"));
  EXPECT_EQ(j["format"], 1);
  EXPECT_EQ(j["name"], "t");
  EXPECT_EQ(j["description"], "two robots");
  EXPECT_EQ(j["robots"], nlohmann::json({"hopper", "walker2d"}));
  EXPECT_EQ(j["seeds"], nlohmann::json({1, 2}));
  EXPECT_EQ(j["variants"], nlohmann::json({"a2", "a3"}));
  // settings as written: every scalar the plan's text
  EXPECT_EQ(j["variant_settings"]["a2"]["partition"], "2x2");
  EXPECT_EQ(j["variant_settings"]["a3"]["policy.hidden"], nlohmann::json({"8", "8"}));
  EXPECT_EQ(j["set"]["iso_sigma"], "0.125");
  EXPECT_EQ(j["budget"]["hopper"]["archive.cells"], "64");
  EXPECT_EQ(j["generalisation"]["multipliers"]["gravity"], nlohmann::json({"0.5", "1.0"}));
  EXPECT_EQ(j["generalisation"]["episodes"], "3");
  EXPECT_EQ(j["perturbations"], nlohmann::json({"gravity", "leg"}));
  EXPECT_EQ(j["plan_text"], kPlan);
  // 2 robots x 2 methods x 2 variants x 2 seeds, seed-major, with their resolved settings
  const auto& units = j["units"];
  ASSERT_EQ(units.size(), 16u);
  EXPECT_EQ(units[0]["id"], "hopper/naive-a2/seed1");
  EXPECT_EQ(units[15]["id"], "walker2d/mixme-a3/seed2");
  EXPECT_EQ(units[8]["seed"], 2);
  EXPECT_EQ(units[1]["variant"], "a3");
  EXPECT_EQ(units[1]["hidden"], nlohmann::json({8, 8}));
  EXPECT_EQ(units[0]["batch_size"], 16);   // the hopper budget
  EXPECT_EQ(units[0]["iterations"], 5);    // set
  EXPECT_EQ(units[4]["batch_size"], 128);  // walker2d: the default
  EXPECT_EQ(units[0]["reset_states"], "per_episode");
}

TEST_F(StudyUnitsTest, TheSamePlanGivesTheSameBytesAndNoTemporaryFile) {
  const fs::path plan_path = dir_ / "plan.yaml";
  std::ofstream(plan_path) << kPlan;
  const StudyPlan plan = read_study_plan(plan_path.string());
  const fs::path results = dir_ / "r";
  write_study_units(plan, results.string());
  const std::string first = read_text(results / "units.json");
  write_study_units(plan, results.string());
  EXPECT_EQ(read_text(results / "units.json"), first);
  EXPECT_EQ(first, study_units_json(plan));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(results)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace mixme
