// The config keys `descriptor` and `reward`: parsed, written back, checked, and turned into
// the robot task (descriptor bounds into the archive, the reward's QD offset).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/reward_kind.h"

namespace mixme {
namespace {

// cfg names this descriptor and reward, and the robot task built from it uses them.
void expect_descriptor_and_reward(const ExperimentConfig& cfg, const std::string& descriptor,
                                  const std::string& reward) {
  EXPECT_EQ(cfg.descriptor, descriptor);
  EXPECT_EQ(cfg.reward, reward);
  const RobotTaskOptions o = robot_task_options(cfg);
  EXPECT_EQ(o.descriptor, parse_descriptor_kind(descriptor));
  EXPECT_EQ(o.robot_options.reward, parse_reward_kind(reward));
}

TEST(DescriptorConfigTest, DefaultsAreFeetContactAndForward) {
  expect_descriptor_and_reward(config_from_yaml("env: ant\n", "test"), "feet_contact", "forward");
}

TEST(DescriptorConfigTest, KeysRoundTripThroughTheRunsYaml) {
  const ExperimentConfig cfg =
      config_from_yaml("env: ant\ndescriptor: final_xy\nreward: omni\n", "test");
  expect_descriptor_and_reward(config_from_yaml(config_to_yaml(cfg), "round trip"), "final_xy",
                               "omni");
}

TEST(DescriptorConfigTest, ErrorsNameTheKeyAndTheValidChoices) {
  ExperimentConfig cfg;
  EXPECT_THAT(
      error_of([&] { apply_config_override("descriptor=feet", &cfg); }),
      AllOf(HasSubstr("descriptor 'feet'"), HasSubstr(join_choices(descriptor_kind_names()))));
  EXPECT_THAT(error_of([&] { apply_config_override("reward=fast", &cfg); }),
              AllOf(HasSubstr("reward 'fast'"), HasSubstr(join_choices(reward_kind_names()))));
  EXPECT_THAT(error_of([] { config_from_yaml("task: sphere\ndescriptor: final_xy\n", "t"); }),
              HasSubstr("robots (env) only"));
  EXPECT_THAT(error_of([] { config_from_yaml("task: sphere\nreward: omni\n", "t"); }),
              HasSubstr("robots (env) only"));
  // A config built in code is checked too.
  ExperimentConfig coded;
  coded.env = "ant";
  coded.descriptor = "xy";
  EXPECT_THAT(error_of([&] { validate_config(&coded); }),
              HasSubstr(join_choices(descriptor_kind_names())));
  // A planar robot has no x-y position to describe.
  const ExperimentConfig hopper = config_from_yaml("env: hopper\ndescriptor: final_xy\n", "t");
  EXPECT_THAT(error_of([&] { build_experiment(hopper); }), HasSubstr("x-y plane"));
}

TEST(DescriptorConfigTest, FinalXyBoundsFeedTheArchiveAndOmniTheOffset) {
  const ExperimentConfig cfg = config_from_yaml(
      "env: ant\ndescriptor: final_xy\nreward: omni\nthreads: 1\nepisode_length: 100\n"
      "archive: {cells: 16, cvt_samples: 400}\n",
      "test");
  const Experiment exp = build_experiment(cfg);
  EXPECT_EQ(exp.config.archive_type, "cvt");
  EXPECT_EQ(exp.config.archive_low, std::vector<double>(2, -30.0));
  EXPECT_EQ(exp.config.archive_high, std::vector<double>(2, 30.0));
  const TaskSpec& spec = exp.task->spec();
  EXPECT_EQ(spec.descriptor_dim, 2u);
  // Ant omni: healthy >= 0, control >= -0.5 x 8, contact >= -5e-4 x 6 x 13 per step.
  EXPECT_NEAR(spec.qd_offset, 100 * (4.0 + 5e-4 * 6 * 13), 1e-9);

  const Experiment feet = build_experiment(config_from_yaml(
      "env: ant\nthreads: 1\nepisode_length: 100\narchive: {cells: 16, cvt_samples: 400}\n", "t"));
  EXPECT_EQ(feet.config.archive_low, std::vector<double>(4, 0.0));
  EXPECT_EQ(feet.config.archive_high, std::vector<double>(4, 1.0));
  EXPECT_NEAR(feet.task->spec().qd_offset, 100 * (2.0 + 4.0 + 5e-4 * 6 * 13), 1e-9);
}

}  // namespace
}  // namespace mixme
