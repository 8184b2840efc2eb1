#pragma once
// Set-ups shared by the tests of training runs and run folders (tests/experiment/): scratch
// subfolders, file contents, the small sphere run they train, metrics.csv without its clock,
// and the checks that two runs reached the same state.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "read_text.h"
#include "unique_temp_dir.h"

namespace mixme::test_support {

// <suite's scratch root>/name, removed first so that a test starts from nothing; created if
// `create`. A suite's root is a UniqueTempDir("<suite>") of this test program, made on first use
// and removed at exit (tests of one program run one at a time).
inline std::filesystem::path fresh_subdir(const std::string& suite, const std::string& name,
                                          bool create = false) {
  static std::map<std::string, std::unique_ptr<UniqueTempDir>> roots;
  std::unique_ptr<UniqueTempDir>& root = roots[suite];
  if (!root) root = std::make_unique<UniqueTempDir>(suite);
  const std::filesystem::path dir = root->path() / name;
  std::filesystem::remove_all(dir);
  if (create) std::filesystem::create_directories(dir);
  return dir;
}

// A validated sphere run that takes well under a second: 20 genes, batches of 64, a 20 x 20
// grid, a checkpoint every 3 iterations.
inline ExperimentConfig small_sphere_config(std::uint64_t iterations, std::uint64_t seed = 11) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  cfg.dimension = 20;
  cfg.batch_size = 64;
  cfg.iterations = iterations;
  cfg.checkpoint_every = 3;
  cfg.seed = seed;
  cfg.archive_grid_shape = {20, 20};
  validate_config(&cfg);
  return cfg;
}

// A validated Hopper run of seconds: batches of 8, one hidden layer of 8, two threads, a CVT
// of `cells` cells from `cvt_samples` samples.
inline ExperimentConfig small_hopper_config(std::uint64_t iterations, std::uint64_t episode_length,
                                            std::uint64_t cells, std::uint64_t cvt_samples) {
  ExperimentConfig cfg;
  cfg.env = "hopper";
  cfg.batch_size = 8;
  cfg.iterations = iterations;
  cfg.episode_length = episode_length;
  cfg.policy_hidden = {8};
  cfg.archive_cells = cells;
  cfg.archive_cvt_samples = cvt_samples;
  cfg.threads = 2;
  validate_config(&cfg);
  return cfg;
}

// One metrics.csv line without its 4th column, wall_time (the one column that differs
// between equal runs), the other fields joined by ','.
inline std::string row_without_time(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) fields.push_back(cell);
  fields.erase(fields.begin() + 3);
  std::string row;
  for (const auto& f : fields) row += (row.empty() ? "" : ",") + f;
  return row;
}

// metrics.csv without the wall_time column, each line ending in ",\n".
inline std::string metrics_without_time(const std::filesystem::path& p) {
  std::stringstream in(read_text(p));
  std::string line, out;
  while (std::getline(in, line)) out += row_without_time(line) + ",\n";
  return out;
}

// Two checkpoints hold the same archive: cells, fill order, genes, fitness and descriptors bit
// for bit.
inline void expect_same_archive(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.filled, b.filled);
  EXPECT_EQ(a.fill_order, b.fill_order);
  EXPECT_EQ(a.agents, b.agents);  // genes bit for bit
  ASSERT_EQ(a.fitness.size(), b.fitness.size());
  EXPECT_EQ(0, std::memcmp(a.fitness.data(), b.fitness.data(), a.fitness.size() * sizeof(double)));
  ASSERT_EQ(a.descriptors.size(), b.descriptors.size());
  EXPECT_EQ(0, std::memcmp(a.descriptors.data(), b.descriptors.data(),
                           a.descriptors.size() * sizeof(double)));
}

// Two checkpoint files hold the same run state (everything but the wall time): iteration,
// counters, config, the archive and a gradient method's learned state.
inline void expect_same_run_state(const std::string& a_path, const std::string& b_path) {
  const Checkpoint a = read_checkpoint(a_path);
  const Checkpoint b = read_checkpoint(b_path);
  EXPECT_EQ(a.iteration, b.iteration);
  EXPECT_EQ(a.counters.evaluations, b.counters.evaluations);
  EXPECT_EQ(a.counters.env_steps, b.counters.env_steps);
  EXPECT_EQ(a.config_yaml, b.config_yaml);
  expect_same_archive(a, b);
  EXPECT_TRUE(a.gradient_state == b.gradient_state) << "the gradient states differ";
}

// Two run folders ended in the same state: their checkpoint.h5 (expect_same_run_state) and
// their metrics.csv but the wall time (metrics_without_time).
inline void expect_same_run(const std::filesystem::path& a, const std::filesystem::path& b) {
  expect_same_run_state((a / "checkpoint.h5").string(), (b / "checkpoint.h5").string());
  EXPECT_EQ(metrics_without_time(a / "metrics.csv"), metrics_without_time(b / "metrics.csv"));
}

}  // namespace mixme::test_support
