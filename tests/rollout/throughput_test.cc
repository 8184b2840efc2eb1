#include "mixme/rollout/throughput.h"

#include <gtest/gtest.h>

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
  // Ratios are timing: `mixme bench` prints them (docs/PERFORMANCE.md); no test asserts them.
  EXPECT_DOUBLE_EQ(r.core_hours(1000, 4096, 300),
                   1000.0 * 4096 * 300 * 4 / r.rollout_steps_per_second_1 / 3600);
  const std::string table = format_throughput_table({r}, 300);
  EXPECT_NE(table.find("hopper"), std::string::npos);
  EXPECT_NE(table.find("b/a"), std::string::npos);
}

}  // namespace
}  // namespace mixme
