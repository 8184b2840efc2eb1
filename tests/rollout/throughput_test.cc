#include "mixme/rollout/throughput.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace mixme {
namespace {

TEST(ThroughputTest, MeasuresEveryRateAndFormatsTheTable) {
  ThroughputOptions options;
  options.robot = "hopper";
  options.seconds = 0.02;
  options.rounds = 1;
  options.threads = 2;
  const ThroughputResult r = measure_throughput(options);
  EXPECT_EQ(r.robot, "hopper");
  EXPECT_EQ(r.partition, "3x1");
  EXPECT_EQ(r.agents, 3u);
  EXPECT_EQ(r.threads, 2);
  EXPECT_EQ(r.frame_skip, 4);
  EXPECT_GT(r.mean_episode_length, 0.0);
  EXPECT_LE(r.mean_episode_length, 300.0);
  EXPECT_GT(r.physics_steps_per_second, 0.0);
  EXPECT_GT(r.rollout_steps_per_second_1, 0.0);
  EXPECT_GT(r.rollout_steps_per_second_n, 0.0);
  EXPECT_GT(r.bare_steps_per_second, 0.0);
  EXPECT_GT(r.policy_seconds_per_step, 0.0);
  // (Ratios are timing; the long test below checks them on an idle machine.)
  EXPECT_DOUBLE_EQ(r.core_hours(1000, 4096, 300),
                   1000.0 * 4096 * 300 * 4 / r.rollout_steps_per_second_1 / 3600);
  const std::string table = format_throughput_table({r}, 300);
  EXPECT_NE(table.find("hopper"), std::string::npos);
  EXPECT_NE(table.find("b/a"), std::string::npos);
}

// The targets of docs/PERFORMANCE.md, on an otherwise idle machine (long test).
TEST(ThroughputTest, HalfCheetahSixAgentsMeetsTheTargets) {
  if (!std::getenv("MIXME_LONG_TESTS")) GTEST_SKIP() << "set MIXME_LONG_TESTS=1";
  ThroughputOptions options;
  options.robot = "halfcheetah";
  options.seconds = 3.0;
  const ThroughputResult r = measure_throughput(options);
  std::printf("%s", format_throughput_table({r}, 300).c_str());
  EXPECT_GE(r.engine_efficiency(), 0.90);
  EXPECT_GE(r.thread_scaling(), 0.90);
}

}  // namespace
}  // namespace mixme
