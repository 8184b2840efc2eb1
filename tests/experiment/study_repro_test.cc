// The committed study results are products of the code: the first iterations of a recorded
// unit, rerun from its config.yaml, give its metrics rows bit for bit (wall clock aside).
// A change that alters results fails here (and in the golden test) and must rerun the
// affected units in the same change (docs/STUDY.md).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>

#include "mixme/experiment/config.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

// Reruns the first iterations of the first committed unit of `candidates` (paths under the
// source tree) and checks its recorded metrics rows bit for bit; skips if none is committed.
void expect_first_rows_repeat(std::initializer_list<const char*> candidates) {
  fs::path unit;
  for (const char* c : candidates) {
    const fs::path p = fs::path(MIXME_SOURCE_DIR) / c;
    if (fs::exists(p / "summary.json")) {
      unit = p;
      break;
    }
  }
  if (unit.empty()) GTEST_SKIP() << "no study unit is committed yet";
  const auto recorded = rows_by_iteration(slurp(unit / "metrics.csv"));
  // The recorded rows of the first iterations (thinned files keep every k-th): up to 3 rows,
  // at most iteration 4, so the check stays short.
  std::uint64_t last = 0;
  int rows = 0;
  for (const auto& [it, row] : recorded) {
    if (it > 4 || rows == 3) break;
    last = it;
    ++rows;
  }
  ASSERT_GE(rows, 2) << unit << " keeps too few early rows";

  ExperimentConfig cfg = config_from_yaml(slurp(unit / "config.yaml"), unit.string());
  cfg.iterations = last;
  cfg.threads = 2;
  std::string templ = (fs::temp_directory_path() / "mixme_repro_XXXXXX").string();
  ASSERT_NE(mkdtemp(templ.data()), nullptr);
  const fs::path run = fs::path(templ) / "run";
  ASSERT_EQ(train_new_run(cfg, run.string(), {.quiet = true}).status, RunStatus::kFinished);
  const auto rerun = rows_by_iteration(slurp(run / "metrics.csv"));
  fs::remove_all(templ);
  for (const auto& [it, row] : recorded) {
    if (it > last) break;
    ASSERT_TRUE(rerun.count(it)) << "iteration " << it;
    EXPECT_EQ(rerun.at(it), row) << unit << ", iteration " << it;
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
