#include "mixme/robots/descriptor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

using test_support::error_of;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(DescriptorTest, NamesParseAndUnknownOnesListTheChoices) {
  EXPECT_THAT(descriptor_kind_names(), ElementsAre("feet_contact", "final_xy"));
  EXPECT_EQ(parse_descriptor_kind("feet_contact"), DescriptorKind::kFeetContact);
  EXPECT_EQ(parse_descriptor_kind("final_xy"), DescriptorKind::kFinalXy);
  const std::string message = error_of([] { parse_descriptor_kind("feet"); });
  EXPECT_THAT(message, HasSubstr("descriptor 'feet'"));
  EXPECT_THAT(message, HasSubstr("feet_contact, final_xy"));
}

TEST(DescriptorTest, FeetContactIsTheRobotsEventsInTheUnitBox) {
  for (const std::string& name : robot_names()) {
    const auto robot = make_robot(name);
    const Descriptor d = make_descriptor(*robot, DescriptorKind::kFeetContact);
    EXPECT_EQ(d.names, robot->event_names()) << name;
    EXPECT_EQ(d.low, std::vector<double>(d.dim(), 0.0)) << name;
    EXPECT_EQ(d.high, std::vector<double>(d.dim(), 1.0)) << name;
  }
}

TEST(DescriptorTest, FinalXyIsTheTorsoInQDaxBoundsOnRobotsThatRoamThePlane) {
  for (const std::string& name : {"ant", "humanoid", "manyagent_ant", "manyagent_swimmer"}) {
    const auto robot = make_robot(name);
    const Descriptor d = make_descriptor(*robot, DescriptorKind::kFinalXy);
    EXPECT_THAT(d.names, ElementsAre("x", "y")) << name;
    EXPECT_THAT(d.low, ElementsAre(-30.0, -30.0)) << name;
    EXPECT_THAT(d.high, ElementsAre(30.0, 30.0)) << name;
    EXPECT_EQ(d.body, robot->main_body()) << name;
  }
  EXPECT_EQ(std::string(mj_id2name(make_robot("ant")->model(), mjOBJ_BODY, 1)), "torso");
  EXPECT_EQ(std::string(mj_id2name(make_robot("humanoid")->model(), mjOBJ_BODY, 1)), "torso");
  for (const std::string& name : {"hopper", "walker2d", "halfcheetah"}) {
    const auto robot = make_robot(name);
    const std::string message =
        error_of([&] { make_descriptor(*robot, DescriptorKind::kFinalXy); });
    EXPECT_THAT(message, HasSubstr("does not move in the x-y plane")) << name;
    EXPECT_THAT(message, HasSubstr("ant, humanoid")) << name;
  }
}

}  // namespace
}  // namespace mixme
