#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/progress.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/stop_signal.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return test_support::fresh_subdir("run_files", name);
}

TEST(RunFolderTest, CreatesNewAndRefusesNonEmpty) {
  const fs::path dir = fresh_dir("create");
  RunFolder folder = RunFolder::create(dir.string());
  folder.write_status(RunStatus::kRunning);
  EXPECT_EQ(folder.read_status(), "running");
  folder.write_status(RunStatus::kFinished);
  EXPECT_EQ(read_text(dir / "status"), "finished\n");
  EXPECT_FALSE(fs::exists(dir / "status.tmp"));
  folder.log("hello");
  folder.log("world");
  const std::string log = read_text(dir / "log.txt");
  EXPECT_THAT(log, ::testing::MatchesRegex("[0-9T:-]+Z hello\n[0-9T:-]+Z world\n"));

  try {
    RunFolder::create(dir.string());
    FAIL() << "a non-empty folder was accepted";
  } catch (const InputError& e) {
    // A run folder with no checkpoint cannot be resumed: the message says how to recover.
    EXPECT_THAT(e.what(), HasSubstr("holds no checkpoint"));
    EXPECT_THAT(e.what(), HasSubstr("Move or remove it"));
  }
  EXPECT_EQ(read_text(dir / "status"), "finished\n");

  const fs::path empty = fresh_dir("empty");
  fs::create_directories(empty);
  EXPECT_NO_THROW(RunFolder::create(empty.string()));
}

TEST(RunFolderTest, OpenExistingNeedsACheckpoint) {
  const fs::path dir = fresh_dir("open");
  EXPECT_THROW(RunFolder::open_existing(dir.string()), InputError);
  fs::create_directories(dir);
  EXPECT_THAT(error_of([&] { RunFolder::open_existing(dir.string()); }), HasSubstr("checkpoint"));
}

IterationMetrics metrics(std::uint64_t it) {
  IterationMetrics m;
  m.iteration = it;
  m.counters.evaluations = 10 * (it + 1);
  m.stats.qd_score = 0.1 * static_cast<double>(it);
  m.stats.num_elites = it;
  m.emitted = {1, 2, 3};
  m.added = {0, 1, 2};
  m.added_total = 3;
  return m;
}

TEST(MetricsCsvTest, HeaderRowsAndResumeTruncation) {
  const fs::path dir = fresh_dir("metrics");
  fs::create_directories(dir);
  const std::string path = (dir / "metrics.csv").string();
  {
    MetricsCsv csv = MetricsCsv::create(path);
    for (std::uint64_t it = 0; it <= 6; ++it) csv.append(metrics(it), 0.5 * it);
  }
  std::string text = read_text(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), metrics_csv_header());
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8);
  EXPECT_THAT(text, HasSubstr("\n3,40,0,1.500,0.30000000000000004,0,0,0,0,3,1,2,3,0,1,2,3\n"));
  // 17 columns in header and rows.
  EXPECT_EQ(std::count(metrics_csv_header().begin(), metrics_csv_header().end(), ','), 16);

  // A crash after the checkpoint at iteration 4 left rows 5 and 6 (and a torn line).
  std::ofstream(path, std::ios::app) << "7,80,0,3.5";
  {
    MetricsCsv csv = MetricsCsv::resume(path, 4);
    csv.append(metrics(5), 9.0);
  }
  text = read_text(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 7);  // header + 0..5
  EXPECT_THAT(text, HasSubstr("\n5,60,0,9.000,"));
  EXPECT_THAT(text, Not(HasSubstr("\n6,")));
  EXPECT_THAT(text, Not(HasSubstr("\n7,")));
}

TEST(MetricsCsvTest, ResumeRejectsAForeignFile) {
  const fs::path dir = fresh_dir("foreign");
  fs::create_directories(dir);
  const std::string path = (dir / "metrics.csv").string();
  std::ofstream(path) << "a,b,c\n1,2,3\n";
  EXPECT_THROW(MetricsCsv::resume(path, 1), InputError);
  EXPECT_EQ(read_text(path), "a,b,c\n1,2,3\n");
}

TEST(ProgressTest, LineHasEveryField) {
  IterationMetrics m = metrics(12);
  m.stats.coverage = 0.25;
  m.stats.max_fitness = 812.5;
  const std::string line = progress_line(m, 1000, 3100, 245);
  EXPECT_EQ(line, "iter=12/1000 evals/s=3.1e+03 qd=1.2 cov=0.2500 max=812.5 eta=4m05s");
  EXPECT_EQ(format_duration(3725), "1h02m");
  EXPECT_EQ(format_duration(9), "9s");

  std::vector<std::string> lines;
  Progress progress(true, 0, 10, 0, [&](const std::string& l) { lines.push_back(l); });
  progress.update(metrics(0), true);
  progress.update(metrics(1));  // within a second of the last: skipped
  progress.update(metrics(2), true);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[1], HasSubstr("iter=2/10"));
}

TEST(StopSignalTest, HandlerOnlyRecordsTheSignal) {
  install_stop_handlers();
  EXPECT_EQ(stop_signal(), 0);
  std::raise(SIGTERM);  // would kill the test without the handler
  EXPECT_EQ(stop_signal(), SIGTERM);
  EXPECT_EQ(exit_code_for_signal(SIGTERM), 143);
  EXPECT_EQ(exit_code_for_signal(SIGINT), 130);
  install_stop_handlers();
  EXPECT_EQ(stop_signal(), 0);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace
}  // namespace mixme
