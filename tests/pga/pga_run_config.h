#pragma once
// The tiny PGA-ME run on Hopper that the run-level PGA tests train (tests/experiment/
// pga_run_test.cc in one process, tests/pga/pga_mpi_check_main.cc over MPI ranks): 8
// offspring of 50 steps, a 300-transition buffer (full and overwriting after the first batch),
// a 16-wide critic.

#include <cstdint>
#include <string>

#include "mixme/experiment/config.h"

namespace mixme::test_support {

inline ExperimentConfig pga_config(const std::string& method, std::uint64_t iterations,
                                   std::uint64_t threads = 2) {
  ExperimentConfig cfg;
  cfg.env = "hopper";
  cfg.method = method;
  cfg.batch_size = 8;
  cfg.iterations = iterations;
  cfg.episode_length = 50;
  cfg.policy_hidden = {8};
  cfg.archive_cells = 16;
  cfg.archive_cvt_samples = 500;
  cfg.threads = threads;
  cfg.seed = 5;
  cfg.variation.td3_buffer = 300;
  cfg.variation.td3_critic_steps = 6;
  cfg.variation.td3_batch = 16;
  cfg.variation.td3_hidden = 16;
  cfg.variation.pg_steps = 3;
  cfg.variation.pg_batch = 16;
  validate_config(&cfg);
  return cfg;
}

}  // namespace mixme::test_support
