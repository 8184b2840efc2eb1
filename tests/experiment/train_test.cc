#include "mixme/experiment/train.h"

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
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/stop_signal.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using test_support::expect_same_run;
using test_support::small_sphere_config;

fs::path fresh_dir(const std::string& name) { return test_support::fresh_subdir("train", name); }

// small_hopper_config with 50-step episodes and a 16-cell CVT, seed 5.
ExperimentConfig hopper_config(std::uint64_t iterations) {
  ExperimentConfig cfg = test_support::small_hopper_config(iterations, 50, 16, 500);
  cfg.seed = 5;
  return cfg;
}

TEST(TrainTest, NewRunWritesTheRunFolder) {
  const fs::path dir = fresh_dir("new");
  const TrainResult r = train_new_run(small_sphere_config(4), dir.string(), {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  EXPECT_EQ(r.iteration, 4u);
  EXPECT_EQ(read_text(dir / "status"), "finished\n");
  const std::string metrics = read_text(dir / "metrics.csv");
  EXPECT_EQ(metrics.substr(0, metrics.find('\n')), metrics_csv_header());
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 5);  // header + iterations 0..4
  EXPECT_THAT(read_text(dir / "config.yaml"), HasSubstr("type: grid"));
  EXPECT_THAT(read_text(dir / "log.txt"), HasSubstr("iter=4/4"));
  const Checkpoint ckpt = read_checkpoint((dir / "checkpoint.h5").string());
  EXPECT_EQ(ckpt.iteration, 4u);
  EXPECT_EQ(ckpt.counters.evaluations, 5u * 64u);
  EXPECT_GT(r.last.stats.num_elites, 0u);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.h5.tmp"));
}

TEST(TrainTest, ExistingNonEmptyFolderIsNeverClobbered) {
  const fs::path dir = fresh_dir("clobber");
  fs::create_directories(dir);
  std::ofstream(dir / "precious.txt") << "keep me";
  EXPECT_THROW(train_new_run(small_sphere_config(2), dir.string(), {.quiet = true}), InputError);
  EXPECT_EQ(read_text(dir / "precious.txt"), "keep me");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(TrainTest, SphereResumeEqualsUninterruptedBitForBit) {
  const fs::path whole = fresh_dir("sphere_whole");
  const fs::path parts = fresh_dir("sphere_parts");
  train_new_run(small_sphere_config(10), whole.string(), {.quiet = true});
  train_new_run(small_sphere_config(5), parts.string(), {.quiet = true});
  const TrainResult r = resume_run(parts.string(), {"iterations=10"}, {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  EXPECT_EQ(r.iteration, 10u);
  expect_same_run(whole, parts);
  EXPECT_EQ(read_text(whole / "config.yaml"), read_text(parts / "config.yaml"));
}

TEST(TrainTest, StopSignalCheckpointsAndResumeContinuesExactly) {
  const fs::path whole = fresh_dir("signal_whole");
  const fs::path parts = fresh_dir("signal_parts");
  train_new_run(small_sphere_config(9), whole.string(), {.quiet = true});

  install_stop_handlers();
  TrainOptions stop_at_4{.quiet = true};
  stop_at_4.on_iteration = [](const IterationMetrics& m) {
    if (m.iteration == 4) std::raise(SIGINT);
  };
  const TrainResult stopped = train_new_run(small_sphere_config(9), parts.string(), stop_at_4);
  EXPECT_EQ(stopped.status, RunStatus::kInterrupted);
  EXPECT_EQ(stopped.signal, SIGINT);
  EXPECT_EQ(stopped.iteration, 4u);
  EXPECT_EQ(read_text(parts / "status"), "interrupted\n");
  EXPECT_EQ(read_checkpoint((parts / "checkpoint.h5").string()).iteration, 4u);

  install_stop_handlers();  // clears the flag
  const TrainResult resumed = resume_run(parts.string(), {}, {.quiet = true});
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  EXPECT_EQ(resumed.status, RunStatus::kFinished);
  expect_same_run(whole, parts);
}

TEST(TrainTest, ResumeAcceptsOnlyIterations) {
  const fs::path dir = fresh_dir("resume_keys");
  train_new_run(small_sphere_config(2), dir.string(), {.quiet = true});
  const std::string before = read_text(dir / "metrics.csv");
  EXPECT_THAT(error_of([&] { resume_run(dir.string(), {"batch_size=3"}, {.quiet = true}); }),
              AllOf(HasSubstr("batch_size"), HasSubstr("only iterations")));
  // Already finished: nothing to do, nothing touched.
  EXPECT_EQ(resume_run(dir.string(), {}, {.quiet = true}).status, RunStatus::kFinished);
  EXPECT_EQ(read_text(dir / "metrics.csv"), before);
}

TEST(TrainTest, BadCheckpointFailsWithoutTouchingTheFolder) {
  const fs::path dir = fresh_dir("bad_ckpt");
  train_new_run(small_sphere_config(3), dir.string(), {.quiet = true});
  const auto ckpt = dir / "checkpoint.h5";
  fs::resize_file(ckpt, fs::file_size(ckpt) / 2);
  const std::string metrics = read_text(dir / "metrics.csv");
  const std::string config = read_text(dir / "config.yaml");
  const auto size = fs::file_size(ckpt);
  EXPECT_THAT(error_of([&] { resume_run(dir.string(), {"iterations=6"}, {.quiet = true}); }),
              HasSubstr("checkpoint.h5"));
  EXPECT_EQ(read_text(dir / "metrics.csv"), metrics);
  EXPECT_EQ(read_text(dir / "config.yaml"), config);
  EXPECT_EQ(read_text(dir / "status"), "finished\n");
  EXPECT_EQ(fs::file_size(ckpt), size);

  fs::remove(ckpt);
  EXPECT_THROW(resume_run(dir.string(), {}, {.quiet = true}), InputError);
  EXPECT_THROW(resume_run((dir / "nowhere").string(), {}, {.quiet = true}), InputError);
}

TEST(TrainTest, RobotResumeEqualsUninterruptedBitForBit) {
  const fs::path whole = fresh_dir("hopper_whole");
  const fs::path parts = fresh_dir("hopper_parts");
  const TrainResult w = train_new_run(hopper_config(3), whole.string(), {.quiet = true});
  EXPECT_EQ(w.status, RunStatus::kFinished);
  EXPECT_GT(w.last.counters.env_steps, 0u);
  train_new_run(hopper_config(1), parts.string(), {.quiet = true});
  resume_run(parts.string(), {"iterations=3"}, {.quiet = true});
  expect_same_run(whole, parts);
  EXPECT_THAT(read_text(whole / "config.yaml"), HasSubstr("type: cvt"));
}

}  // namespace
}  // namespace mixme
