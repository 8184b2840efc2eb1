// The committed study results are products of the code: the first iterations of a recorded
// unit, rerun from its config.yaml, give its metrics rows bit for bit (wall clock aside).
// A change that alters results fails here (and in the golden test) and must rerun the
// affected units in the same change (docs/STUDY.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/read_text.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

// iteration -> row without the wall_time column.
std::map<std::uint64_t, std::string> rows_by_iteration(const std::string& csv) {
  std::map<std::uint64_t, std::string> out;
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::string f, row;
    for (int col = 0; std::getline(fields, f, ','); ++col) {
      if (col != 3) row += f + ",";
    }
    out[std::stoull(line)] = row;
  }
  return out;
}

// Reruns the first iterations of a recorded unit (its folder) from its own config.yaml and
// checks its recorded metrics rows bit for bit: up to max_rows rows, at most iteration 4.
void expect_unit_first_rows_repeat(const fs::path& unit, int max_rows = 3) {
  const auto recorded = rows_by_iteration(read_text(unit / "metrics.csv"));
  // The recorded rows of the first iterations (thinned files keep every k-th), so the check
  // stays short.
  std::uint64_t last = 0;
  int rows = 0;
  for (const auto& [it, row] : recorded) {
    if (it > 4 || rows == max_rows) break;
    last = it;
    ++rows;
  }
  ASSERT_GE(rows, 2) << unit << " keeps too few early rows";

  ExperimentConfig cfg = config_from_yaml(read_text(unit / "config.yaml"), unit.string());
  cfg.iterations = last;
  cfg.threads = 2;
  std::string templ = (fs::temp_directory_path() / "mixme_repro_XXXXXX").string();
  ASSERT_NE(mkdtemp(templ.data()), nullptr);
  const fs::path run = fs::path(templ) / "run";
  ASSERT_EQ(train_new_run(cfg, run.string(), {.quiet = true}).status, RunStatus::kFinished);
  const auto rerun = rows_by_iteration(read_text(run / "metrics.csv"));
  fs::remove_all(templ);
  for (const auto& [it, row] : recorded) {
    if (it > last) break;
    ASSERT_TRUE(rerun.count(it)) << "iteration " << it;
    EXPECT_EQ(rerun.at(it), row) << unit << ", iteration " << it;
  }
}

// The first committed unit of `candidates` (paths under the source tree); skips if none is.
void expect_first_rows_repeat(std::initializer_list<const char*> candidates) {
  for (const char* c : candidates) {
    const fs::path p = fs::path(MIXME_SOURCE_DIR) / c;
    if (fs::exists(p / "summary.json")) return expect_unit_first_rows_repeat(p);
  }
  GTEST_SKIP() << "no study unit is committed yet";
}

// Per robot of a recorded plan folder (results/<plan>), its first recorded unit in path
// order; empty if none is recorded.
std::vector<fs::path> first_unit_per_robot(const fs::path& plan_dir) {
  std::vector<fs::path> units;
  if (!fs::is_directory(plan_dir)) return units;
  std::vector<fs::path> robots;
  for (const auto& e : fs::directory_iterator(plan_dir)) {
    if (e.is_directory()) robots.push_back(e.path());
  }
  std::sort(robots.begin(), robots.end());
  for (const fs::path& robot : robots) {
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(robot)) {
      if (e.path().filename() == "summary.json") found.push_back(e.path().parent_path());
    }
    std::sort(found.begin(), found.end());
    if (!found.empty()) units.push_back(found.front());
  }
  return units;
}

// The descriptor dimension and cells of a recorded unit's archive (config.yaml): a rerun's
// cost is dominated by its CVT k-means (each test process has its own centroid cache).
std::pair<std::size_t, std::uint64_t> archive_size(const fs::path& unit) {
  const ExperimentConfig cfg = config_from_yaml(read_text(unit / "config.yaml"), unit.string());
  return {cfg.archive_low.size(), cfg.archive_cells};
}

// The paper-protocol plan (reset_states: per_slot): a recorded unit of each robot reruns bit
// for bit from its own config.yaml (its first 2 rows). About a minute once every robot is
// recorded (five CVTs): label "long", run by CI (tests/experiment/extra.cmake).
TEST(StudyRepro, DISABLED_PaperProtocolUnitOfEachRobotRepeatsBitForBit) {
  const auto units = first_unit_per_robot(fs::path(MIXME_SOURCE_DIR) / "results/paper-protocol");
  if (units.empty()) GTEST_SKIP() << "no paper-protocol unit is committed yet";
  for (const fs::path& unit : units) {
    SCOPED_TRACE(unit.string());
    EXPECT_NE(read_text(unit / "config.yaml").find("reset_states: per_slot"), std::string::npos);
    expect_unit_first_rows_repeat(unit, 2);
  }
}

// Every plan recorded under results/: one unit reruns from its config.yaml (a unit that
// cannot be rerun from its own files, as the scaling study's once could not, fails here).
TEST(StudyRepro, OneUnitOfEveryRecordedPlanRepeatsBitForBit) {
  const fs::path results = fs::path(MIXME_SOURCE_DIR) / "results";
  std::vector<fs::path> plans;
  for (const auto& e : fs::directory_iterator(results)) {
    if (e.is_directory() && fs::exists(e.path() / "plan.yaml")) plans.push_back(e.path());
  }
  std::sort(plans.begin(), plans.end());
  ASSERT_FALSE(plans.empty());
  for (const fs::path& plan : plans) {
    std::vector<fs::path> units;
    for (const auto& e : fs::recursive_directory_iterator(plan)) {
      if (e.path().filename() == "summary.json") units.push_back(e.path().parent_path());
    }
    if (units.empty()) continue;
    std::sort(units.begin(), units.end());
    // The unit with the cheapest archive (fewest descriptor dimensions, then cells).
    std::stable_sort(units.begin(), units.end(), [](const fs::path& a, const fs::path& b) {
      return archive_size(a) < archive_size(b);
    });
    SCOPED_TRACE(units.front().string());
    expect_unit_first_rows_repeat(units.front(), 2);
  }
}

// The cheapest recorded units first; the first one committed is checked.
TEST(StudyRepro, FirstIterationsOfACommittedUnitRepeatBitForBit) {
  expect_first_rows_repeat({
      "results/cpu-scale/hopper/mixme/seed1",
      "results/cpu-scale/halfcheetah/mixme/seed1",
      "results/cpu-scale/halfcheetah/single/seed1",
      "results/cpu-scale/hopper/single/seed1",
      "results/cpu-scale/walker2d/mixme/seed1",
  });
}

// The policy-size plan's units take their policy size from a configs/paper/policy-size base.
TEST(StudyRepro, FirstIterationsOfACommittedPolicySizeUnitRepeatBitForBit) {
  expect_first_rows_repeat({
      "results/cpu-scale-policy-size/hopper/mixme-h16/seed1",
      "results/cpu-scale-policy-size/hopper/single-h128/seed1",
      "results/cpu-scale-policy-size/halfcheetah/single-h16/seed1",
      "results/cpu-scale-policy-size/halfcheetah/single-h64/seed1",
  });
}

}  // namespace
}  // namespace mixme
