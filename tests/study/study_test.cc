#include "mixme/study/study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/input_error.h"
#include "../support/read_text.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/run_lock.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/study/study_plan.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

using test_support::read_text;

class StudyTest : public ::testing::Test {
 protected:
  // Results and run folders in the test's folder, no progress lines.
  StudyOptions quiet_options() const {
    StudyOptions o;
    o.results_dir = (dir_ / "results").string();
    o.runs_dir = (dir_ / "runs").string();
    o.quiet = true;
    return o;
  }
  fs::path plan(const std::string& text) {
    const fs::path p = dir_ / "studies" / "plan.yaml";
    write(p, text);
    return p;
  }
  // The plan of `text`, read from the file plan() writes.
  StudyPlan read_plan(const std::string& text) { return read_study_plan(plan(text).string()); }
  std::string error_of(const std::string& text) {
    try {
      study_units(read_plan(text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  test_support::UniqueTempDir tmp_{"study"};
  const fs::path dir_ = tmp_.path();
};

TEST_F(StudyTest, UnitsAreSeedMajorAndLayerBaseSetBudgetVariant) {
  write(dir_ / "configs" / "hopper-mixme.yaml",
        "iterations: 9\nbatch_size: 7\neta: 3\niso_sigma: 0.5\nline_sigma: 0.25\n");
  write(dir_ / "configs" / "hopper-naive.yaml", "iterations: 9\neta: 4\n");
  const fs::path p = plan(
      "name: t\nrobots: [hopper]\nmethods: [naive, mixme]\nseeds: [4, 2]\n"
      "base: ../configs/{robot}-{method}.yaml\n"
      "set: {iterations: 5, iso_sigma: 0.125}\n"
      "budget: {hopper: {iterations: 6, batch_size: 11}}\n"
      "variants:\n  small: {policy: {hidden: [8]}}\n  wide: {policy.hidden: [32, 32], eta: 99}\n");
  const auto units = study_units(read_study_plan(p.string()));
  std::vector<std::string> ids;
  for (const auto& u : units) ids.push_back(u.id());
  EXPECT_THAT(ids, ::testing::ElementsAre("hopper/naive-small/seed4", "hopper/naive-wide/seed4",
                                          "hopper/mixme-small/seed4", "hopper/mixme-wide/seed4",
                                          "hopper/naive-small/seed2", "hopper/naive-wide/seed2",
                                          "hopper/mixme-small/seed2", "hopper/mixme-wide/seed2"));
  const ExperimentConfig& mixme_small = units[2].config;
  EXPECT_EQ(mixme_small.env, "hopper");
  EXPECT_EQ(mixme_small.method, "mixme");
  EXPECT_EQ(mixme_small.seed, 4u);
  EXPECT_EQ(mixme_small.iterations, 6u);              // budget over set over base
  EXPECT_EQ(mixme_small.batch_size, 11u);             // budget over base
  EXPECT_EQ(mixme_small.variation.eta, 3.0);          // base
  EXPECT_EQ(mixme_small.variation.iso_sigma, 0.125);  // set over base
  EXPECT_EQ(mixme_small.variation.line_sigma, 0.25);  // base
  EXPECT_EQ(mixme_small.policy_hidden, std::vector<std::uint64_t>({8}));
  const ExperimentConfig& mixme_wide = units[3].config;
  EXPECT_EQ(mixme_wide.variation.eta, 99.0);  // variant over base
  EXPECT_EQ(mixme_wide.policy_hidden, std::vector<std::uint64_t>({32, 32}));
  EXPECT_EQ(units[0].config.variation.eta, 4.0);  // naive's own base file

  const auto only = filter_units(units, "hopper/mixme-*/seed2");
  ASSERT_EQ(only.size(), 2u);
  EXPECT_EQ(only[0].id(), "hopper/mixme-small/seed2");
  EXPECT_THROW(filter_units(units, "ant/*"), InputError);
}

TEST_F(StudyTest, SeedCountMeansOneToN) {
  const auto plan_ = read_plan("name: t\nrobots: [hopper]\nseeds: 3\n");
  EXPECT_EQ(plan_.seeds, std::vector<std::uint64_t>({1, 2, 3}));
  EXPECT_EQ(plan_.methods, std::vector<std::string>({"single", "naive", "mixme"}));
  EXPECT_FALSE(plan_.has_generalisation);
}

TEST_F(StudyTest, BadPlansNameTheProblemAndTheChoices) {
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 2\nbugdet: {}\n"),
              HasSubstr("unknown key 'bugdet' (valid: name, description, robots"));
  EXPECT_THAT(error_of("name: t\nrobots: [hoper]\nseeds: 2\n"),
              HasSubstr("unknown robot 'hoper' (valid: ant, halfcheetah, hopper"));
  EXPECT_THAT(
      error_of("name: t\nrobots: [hopper]\nmethods: [mix]\nseeds: 2\n"),
      HasSubstr(
          "unknown method 'mix' (valid: single, naive, mixme, pga-single, pga-naive, pga-mixme)"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\n"), HasSubstr("'seeds' is missing"));
  EXPECT_THAT(error_of("robots: [hopper]\nseeds: 1\n"), HasSubstr("'name' is missing"));
  EXPECT_THAT(error_of("name: a/b\nrobots: [hopper]\nseeds: 1\n"), HasSubstr("may only hold"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: [1, 1]\n"), HasSubstr("repeats"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: -2\n"),
              HasSubstr("expected a non-negative integer, got '-2'"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\nbudget: {ant: {iterations: 2}}\n"),
              HasSubstr("unknown robot (not in robots) 'ant'"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\nbudget: {hopper: {iteratons: 2}}\n"),
              HasSubstr("unit hopper/single/seed1: budget.hopper: unknown config key 'iteratons'"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\nbase: nowhere/{robot}.yaml\n"),
              HasSubstr("nowhere/hopper.yaml' does not exist"));
  EXPECT_THAT(
      error_of("name: t\nrobots: [hopper]\nseeds: 1\ngeneralisation: {perturbations: [wind]}\n"),
      HasSubstr("unknown perturbation 'wind' (valid: gravity, leg)"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\ngeneralisation: {episodes: 0}\n"),
              HasSubstr("episodes must be in 1..100000"));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\nseeds: 2\n"),
              ::testing::AnyOf(HasSubstr("appears twice"), HasSubstr("not valid YAML")));
  EXPECT_THAT(error_of("name: t\nrobots: [hopper]\nseeds: 1\nset: {iterations: -1}\n"),
              HasSubstr("iterations"));
  EXPECT_THAT(test_support::error_of([&] { read_study_plan((dir_ / "missing.yaml").string()); }),
              HasSubstr("is not a readable file"));
}

TEST(StudyThinning, KeepsFirstLastAndEvenlySpacedRowsWhole) {
  std::string csv = "iteration,x\n";
  for (int i = 0; i <= 1000; ++i) csv += std::to_string(i) + "," + std::to_string(i * 2) + "\n";
  const std::string thin = thin_metrics_csv(csv, 200);
  std::stringstream in(thin);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "iteration,x");
  std::vector<int> its;
  while (std::getline(in, line)) {
    const int it = std::stoi(line);
    EXPECT_EQ(line, std::to_string(it) + "," + std::to_string(it * 2));
    its.push_back(it);
  }
  EXPECT_LE(its.size(), 200u);
  EXPECT_GE(its.size(), 150u);
  EXPECT_EQ(its.front(), 0);
  EXPECT_EQ(its.back(), 1000);
  EXPECT_EQ(its[1] - its[0], its[2] - its[1]);
  const std::string short_csv = "a\n1\n2\n3\n";
  EXPECT_EQ(thin_metrics_csv(short_csv, 200), short_csv);
}

TEST(StudyGlob, StarsMatchAnyRun) {
  EXPECT_TRUE(glob_match("ant/*/seed1", "ant/mixme/seed1"));
  EXPECT_FALSE(glob_match("ant/*/seed1", "ant/mixme/seed10"));
  EXPECT_TRUE(glob_match("*seed1*", "ant/mixme/seed10"));
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_FALSE(glob_match("hopper/*", "ant/x"));
}

// Metrics rows without the wall-clock column.
std::vector<std::string> rows_without_wall(const std::string& csv) {
  std::vector<std::string> out;
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string f, row;
    for (int col = 0; std::getline(fields, f, ','); ++col) {
      if (col != 3) row += f + ",";
    }
    out.push_back(row);
  }
  return out;
}

// The plan text of a one-seed Hopper study "tiny" with these methods, `set` keys and further
// top-level lines.
std::string tiny_hopper_plan(const std::string& methods, const std::string& set,
                             const std::string& more = "") {
  return "name: tiny\nrobots: [hopper]\nmethods: [" + methods + "]\nseeds: 1\nset: {" + set +
         "}\n" + more;
}

TEST_F(StudyTest, RunRecordsUnitsSkipsRecordedOnesAndResumesAnInterruptedOne) {
  const std::string generalisation =
      "generalisation: {episodes: 3, elites: 2, multipliers: {gravity: [0.5, 1.0], leg: [1.0]}}\n";
  const StudyPlan p = read_plan(
      tiny_hopper_plan("naive, mixme",
                       "iterations: 3, batch_size: 8, episode_length: 30, checkpoint_every: 1, "
                       "archive: {cells: 16, cvt_samples: 500}, policy.hidden: [8], threads: 2",
                       generalisation));
  StudyOptions o = quiet_options();
  std::vector<std::string> recorded;
  o.on_recorded = [&](const StudyUnit& u, const std::string&) { recorded.push_back(u.id()); };

  // First sitting: one unit only.
  o.max_units = 1;
  install_stop_handlers();
  StudyResult r = run_study(p, o);
  EXPECT_EQ(r.recorded_now, 1u);
  EXPECT_EQ(r.units, 2u);
  ASSERT_EQ(recorded, std::vector<std::string>({"hopper/naive/seed1"}));
  const fs::path unit = dir_ / "results" / "hopper" / "naive" / "seed1";
  for (const char* f : {"config.yaml", "metrics.csv", "generalise_gravity.csv",
                        "generalise_leg.csv", "summary.json"}) {
    EXPECT_TRUE(fs::is_regular_file(unit / f)) << f;
  }
  EXPECT_FALSE(fs::exists(unit / "checkpoint.h5"));  // checkpoints are never recorded
  EXPECT_TRUE(fs::is_regular_file(dir_ / "results" / "plan.yaml"));
  const auto s = nlohmann::json::parse(read_text(unit / "summary.json"));
  EXPECT_EQ(s["unit"], "hopper/naive/seed1");
  EXPECT_EQ(s["agents"], 3);
  EXPECT_EQ(s["iterations"], 3);
  EXPECT_EQ(s["evaluations"], 8 * 4);
  EXPECT_EQ(s["cells"], 16);
  EXPECT_GT(s["core_seconds"]["train"].get<double>(), 0.0);
  EXPECT_GT(s["core_seconds"]["generalise"].get<double>(), 0.0);
  EXPECT_FALSE(s["commit"].get<std::string>().empty());
  // The summary is the last metrics row.
  const std::string metrics = read_text(unit / "metrics.csv");
  const std::string last = metrics.substr(metrics.rfind('\n', metrics.size() - 2) + 1);
  EXPECT_EQ(std::stod(last.substr(0, last.find(','))), 3.0);
  const std::string gravity = read_text(unit / "generalise_gravity.csv");
  EXPECT_EQ(std::count(gravity.begin(), gravity.end(), '\n'), 3);  // header + 2 multipliers
  EXPECT_THAT(gravity, HasSubstr(",2,3,"));                        // 2 elites, 3 episodes

  // Second sitting: the next unit is interrupted after its initial batch...
  o.max_units = 0;
  o.print = [](const std::string& line) {
    if (line.find("hopper/mixme/seed1: training") != std::string::npos) request_stop(SIGINT);
  };
  r = run_study(p, o);
  EXPECT_EQ(r.signal, SIGINT);
  EXPECT_EQ(r.recorded_now, 0u);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "hopper" / "mixme" / "seed1" / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "results" / "hopper" / "mixme" / "seed1" / "summary.json"));
  EXPECT_EQ(study_status(p, o).states[1], UnitState::kInProgress);

  // ...and the third resumes it; the recorded unit is left alone.
  install_stop_handlers();
  o.print = {};
  const std::string naive_summary = read_text(unit / "summary.json");
  r = run_study(p, o);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.recorded_now, 1u);
  EXPECT_EQ(r.recorded_total, 2u);
  EXPECT_EQ(read_text(unit / "summary.json"), naive_summary);
  EXPECT_EQ(study_status(p, o).recorded, 2u);

  // The resumed unit equals an uninterrupted run of it.
  StudyOptions fresh = o;
  fresh.results_dir = (dir_ / "results2").string();
  fresh.runs_dir = (dir_ / "runs2").string();
  fresh.only = "hopper/mixme/*";
  run_study(p, fresh);
  const fs::path a = dir_ / "results" / "hopper" / "mixme" / "seed1";
  const fs::path b = dir_ / "results2" / "hopper" / "mixme" / "seed1";
  EXPECT_EQ(rows_without_wall(read_text(a / "metrics.csv")),
            rows_without_wall(read_text(b / "metrics.csv")));
  EXPECT_EQ(read_text(a / "generalise_leg.csv"), read_text(b / "generalise_leg.csv"));
  EXPECT_EQ(read_text(a / "config.yaml"), read_text(b / "config.yaml"));
}

TEST_F(StudyTest, RefusesARunFolderTrainedWithAnotherConfig) {
  const std::string text =
      tiny_hopper_plan("naive",
                       "iterations: 2, batch_size: 8, episode_length: 20, checkpoint_every: 1, "
                       "archive: {cells: 16, cvt_samples: 500}, policy.hidden: [8], threads: 1");
  StudyOptions o = quiet_options();
  o.print = [](const std::string& line) {
    if (line.find("training") != std::string::npos) request_stop(SIGINT);
  };
  install_stop_handlers();
  run_study(read_plan(text), o);
  install_stop_handlers();
  o.print = {};
  std::string changed = text;
  changed.replace(changed.find("batch_size: 8"), 13, "batch_size: 9");
  EXPECT_THAT(test_support::error_of([&] { run_study(read_plan(changed), o); }),
              AllOf(HasSubstr("was trained with another config"), HasSubstr("batch_size")));
}

TEST_F(StudyTest, TimeLeftOfASelectionEstimatesFromEveryRecordedUnitOfThePlan) {
  // A run of one seed (--only "*/seed2") once estimated every robot from the units of its own
  // selection recorded so far (the cheapest robot first): seed 1's units of the same robot
  // and method now set the estimate, else the robot's.
  const StudyPlan p = read_plan(
      "name: tiny\nrobots: [hopper, walker2d]\nmethods: [naive, mixme]\nseeds: 2\n"
      "set: {iterations: 2, batch_size: 8, episode_length: 20, checkpoint_every: 1, "
      "archive: {cells: 16, cvt_samples: 500}, policy.hidden: [8], threads: 1}\n");
  const auto fake = [&](const std::string& unit, double train_wall) {
    write(dir_ / "results" / unit / "summary.json",
          "{\"wall_seconds\": {\"train\": " + std::to_string(train_wall) +
              ", \"generalise\": 0, \"correct\": 0}}");
  };
  fake("hopper/naive/seed1", 100);
  fake("hopper/mixme/seed1", 300);
  fake("walker2d/naive/seed1", 1000);  // walker2d/mixme/seed1 not recorded: the robot's mean
  StudyOptions o = quiet_options();
  o.only = "*/seed2";
  std::vector<std::string> lines;
  o.print = [&](const std::string& line) {
    lines.push_back(line);
    request_stop(SIGINT);  // the estimate is all this test needs
  };
  install_stop_handlers();
  run_study(p, o);
  install_stop_handlers();
  ASSERT_FALSE(lines.empty());
  // 100 + 300 + 1000 + 1000 seconds
  EXPECT_THAT(lines[0], AllOf(HasSubstr("4 units, 0 recorded"), HasSubstr("time left ~40m00s")));
}

TEST_F(StudyTest, LeavesAUnitWhoseRunFolderAnotherProcessHoldsAndCleansStaleTmp) {
  // Issue 26: a second `study run` once moved a live unit's folder aside. A held folder is
  // skipped, never moved or written; a dead recorder's <unit>.tmp-<pid> is removed.
  const StudyPlan p = read_plan(tiny_hopper_plan(
      "naive",
      "iterations: 1, batch_size: 4, episode_length: 10, archive: {cells: 8, cvt_samples: 200}, "
      "policy.hidden: [4], threads: 1"));
  StudyOptions o = quiet_options();
  std::vector<std::string> lines;
  o.print = [&](const std::string& l) { lines.push_back(l); };
  const fs::path unit_run = dir_ / "runs" / "hopper" / "naive" / "seed1";
  fs::create_directories(unit_run);
  write(unit_run / "log.txt", "another process's run, no checkpoint yet\n");
  {
    const RunLock other = RunLock::acquire(unit_run.string());
    const StudyResult r = run_study(p, o);
    EXPECT_EQ(r.recorded_now, 0u);
    EXPECT_TRUE(fs::exists(unit_run / "log.txt")) << "the held folder was moved";
    bool said = false;
    for (const auto& l : lines) said = said || l.find("another process") != std::string::npos;
    EXPECT_TRUE(said);
  }
  // Released: the folder (no checkpoint) is moved aside and the unit runs; a stale tmp of a
  // process that no longer exists is cleaned up when the unit is recorded.
  const fs::path stale = dir_ / "results" / "hopper" / "naive" / "seed1.tmp-999999999";
  fs::create_directories(stale);
  const StudyResult r = run_study(p, o);
  EXPECT_EQ(r.recorded_now, 1u);
  EXPECT_FALSE(fs::exists(stale));
}

}  // namespace
}  // namespace mixme
