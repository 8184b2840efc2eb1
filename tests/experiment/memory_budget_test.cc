#include "mixme/experiment/memory_budget.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdint>
#include <limits>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/experiment/experiment.h"

namespace mixme {
namespace {

ExperimentConfig hopper(std::vector<std::uint64_t> hidden) {
  ExperimentConfig cfg;
  cfg.env = "hopper";
  cfg.policy_hidden = std::move(hidden);
  cfg.threads = 2;
  validate_config(&cfg);
  return cfg;
}

std::string budget_error(const ExperimentConfig& cfg) {
  return test_support::error_of([&] { check_memory_budget(cfg); });
}

TEST(MemoryBudget, GenesMatchTheTaskLayout) {
  for (const auto& hidden : {std::vector<std::uint64_t>{64, 64}, {8}, {32, 16, 8}}) {
    const ExperimentConfig cfg = hopper(hidden);
    const MemoryEstimate e = estimate_memory(cfg);
    EXPECT_EQ(e.genes_per_team, make_task(cfg)->spec().layout.total());
    EXPECT_EQ(e.cells, cfg.archive_cells);
    // The archive holds cells x genes floats; writing a checkpoint two more copies (the
    // HDF5 image and the sealed file bytes).
    EXPECT_GE(e.archive, e.cells * e.genes_per_team * sizeof(Gene));
    EXPECT_GE(e.checkpoint, 2 * e.cells * e.genes_per_team * sizeof(Gene));
    EXPECT_GE(e.batch, cfg.batch_size * e.genes_per_team * sizeof(Gene));
    EXPECT_EQ(e.threads, 2u);
    EXPECT_GE(e.policies, 2 * e.genes_per_team * sizeof(float));  // a packed copy per thread
  }
}

TEST(MemoryBudget, ParticleThreadsAreCounted) {
  ExperimentConfig cfg;
  cfg.env = "simple_spread";
  cfg.agents = 12;
  cfg.threads = 3;
  validate_config(&cfg);
  const MemoryEstimate e = estimate_memory(cfg);
  EXPECT_EQ(e.genes_per_team, make_task(cfg)->spec().layout.total());
  EXPECT_EQ(e.threads, 3u);
  EXPECT_GE(e.policies, 3 * e.genes_per_team * sizeof(float));
}

TEST(MemoryBudget, BenchmarkGenesAreTheDimension) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  cfg.dimension = 1000;
  cfg.archive_grid_shape = {50, 40};
  validate_config(&cfg);
  const MemoryEstimate e = estimate_memory(cfg);
  EXPECT_EQ(e.genes_per_team, 1000u);
  EXPECT_EQ(e.cells, 2000u);
  EXPECT_EQ(e.policies, 0u);
}

TEST(MemoryBudget, AbsurdPoliciesAreRefusedWithTheFigure) {
  // Observed: 100000,100000 crashed (SIGSEGV) and 3000..10000 threw a bare bad_alloc.
  for (std::uint64_t h : {3000u, 10000u, 100000u}) {
    const std::string error = budget_error(hopper({h, h}));
    EXPECT_THAT(error, HasSubstr("this run needs about")) << h;
    EXPECT_THAT(error, HasSubstr("policy.hidden")) << h;
  }
  // Sizes whose products overflow 64 bits saturate instead of wrapping to a small figure
  // (validate_config refuses them first, by range; the estimate holds even without it).
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max() / 2;
  ExperimentConfig unchecked = hopper({64, 64});
  unchecked.policy_hidden = {huge, huge};
  const MemoryEstimate e = estimate_memory(unchecked);
  EXPECT_EQ(e.total(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_THAT(budget_error(unchecked), HasSubstr("more than 16 EiB"));
  try {
    hopper({huge, huge});
    ADD_FAILURE() << "validate_config accepted hidden sizes of 2^63";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("policy.hidden' = "));
    EXPECT_THAT(err.what(), HasSubstr("out of range"));
  }
}

TEST(MemoryBudget, EveryThreadCountsItsPoliciesAndSimulationData) {
  // Issue 26: threads=4096 on a tiny hopper run peaked at 13.4 GB against an estimate of
  // 281.5 MiB. Each thread now counts its packed MLPs and its mjData.
  ExperimentConfig cfg = hopper({8});
  cfg.threads = 4096;
  const MemoryEstimate many = estimate_memory(cfg);
  cfg.threads = 1;
  const MemoryEstimate one = estimate_memory(cfg);
  EXPECT_EQ(many.policies, 4096 * one.policies);
  EXPECT_GT(one.policies, 100u * 1024u);  // mjData's stack dominates a tiny policy
  cfg.threads = 4096;
  cfg.memory_limit = "1G";
  EXPECT_THAT(budget_error(cfg), HasSubstr("4096 threads"));
}

TEST(MemoryBudget, DefaultRunFitsAndConfiguredLimitsApply) {
  ExperimentConfig cfg = hopper({64, 64});
  EXPECT_NO_THROW(check_memory_budget(cfg));
  cfg.memory_limit = "1M";
  EXPECT_THAT(budget_error(cfg), HasSubstr("memory_limit = 1M"));
  cfg.memory_limit = "auto";
  ::setenv("MIXME_MEMORY_LIMIT", "2M", 1);
  EXPECT_THAT(budget_error(cfg), HasSubstr("MIXME_MEMORY_LIMIT=2M"));
  ::setenv("MIXME_MEMORY_LIMIT", "garbage", 1);
  EXPECT_THAT(budget_error(cfg), HasSubstr("not a memory size"));
  ::unsetenv("MIXME_MEMORY_LIMIT");
  // The key wins over the environment.
  cfg.memory_limit = "64G";
  ::setenv("MIXME_MEMORY_LIMIT", "1M", 1);
  EXPECT_EQ(memory_limit(cfg), std::min<std::uint64_t>(64ull << 30, *machine_memory()));
  ::unsetenv("MIXME_MEMORY_LIMIT");
}

TEST(MemoryBudget, ParsesSizes) {
  EXPECT_EQ(parse_memory_size("1048576", "t"), 1048576u);
  EXPECT_EQ(parse_memory_size("512M", "t"), 512ull << 20);
  EXPECT_EQ(parse_memory_size("4G", "t"), 4ull << 30);
  EXPECT_EQ(parse_memory_size("4GiB", "t"), 4ull << 30);
  EXPECT_EQ(parse_memory_size("1.5 GB", "t"), 3ull << 29);
  EXPECT_EQ(parse_memory_size("2t", "t"), 2ull << 40);
  for (const char* bad : {"", "G", "-1G", "1..2G", "4X", "0", "1e3", "99999999999T"}) {
    EXPECT_THROW(parse_memory_size(bad, "t"), InputError) << bad;
  }
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(3ull << 29), "1.5 GiB");
}

}  // namespace
}  // namespace mixme
