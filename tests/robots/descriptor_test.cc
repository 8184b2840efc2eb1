#include "mixme/robots/descriptor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

TEST(DescriptorTest, NamesParseAndUnknownOnesListTheChoices) {
  const std::vector<DescriptorKind> table = descriptor_table();
  ASSERT_GE(table.size(), 2u);
  EXPECT_EQ(default_descriptor_kind(), table[0]);
  EXPECT_STREQ(table[0]->name, "feet_contact");
  for (DescriptorKind kind : table) EXPECT_EQ(parse_descriptor_kind(kind->name), kind);
  EXPECT_EQ(parse_descriptor_kind("final_xy")->name, std::string("final_xy"));
  const std::string message = error_of([] { parse_descriptor_kind("feet"); });
  EXPECT_THAT(message, HasSubstr("descriptor 'feet'"));
  EXPECT_THAT(message, HasSubstr(join_choices(descriptor_kind_names())));
}

// Every entry gives names and bounds of one size on every robot that provides it, and a
// reason naming the robots that do on every other.
TEST(DescriptorTest, EveryEntryDefinesItsBoundsOrSaysWhoProvidesIt) {
  for (DescriptorKind kind : descriptor_table()) {
    const std::vector<std::string> providers = robots_providing(kind);
    for (const std::string& name : robot_names()) {
      const auto robot = make_robot(name);
      Descriptor d;
      if (try_make_descriptor(*robot, kind, &d)) {
        EXPECT_EQ(d.kind, kind);
        EXPECT_GE(d.dim(), 1u) << kind->name << " " << name;
        EXPECT_EQ(d.low.size(), d.dim());
        EXPECT_EQ(d.high.size(), d.dim());
        for (std::size_t k = 0; k < d.dim(); ++k) EXPECT_LT(d.low[k], d.high[k]);
      } else {
        const std::string message = error_of([&] { make_descriptor(*robot, kind); });
        EXPECT_THAT(message, HasSubstr("robot '" + name + "'"));
        EXPECT_THAT(message, HasSubstr("robots that provide " + std::string(kind->name) + ": " +
                                       join_choices(providers)));
      }
    }
  }
}

TEST(DescriptorTest, FeetContactIsTheRobotsEventsInTheUnitBox) {
  for (const std::string& name : robot_names()) {
    const auto robot = make_robot(name);
    const Descriptor d = make_descriptor(*robot, parse_descriptor_kind("feet_contact"));
    EXPECT_EQ(d.names, robot->event_names()) << name;
    EXPECT_EQ(d.low, std::vector<double>(d.dim(), 0.0)) << name;
    EXPECT_EQ(d.high, std::vector<double>(d.dim(), 1.0)) << name;
  }
}

TEST(DescriptorTest, FinalXyIsTheTorsoInQDaxBoundsOnRobotsThatRoamThePlane) {
  for (const std::string& name : {"ant", "humanoid", "manyagent_ant", "manyagent_swimmer"}) {
    const auto robot = make_robot(name);
    const Descriptor d = make_descriptor(*robot, parse_descriptor_kind("final_xy"));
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
        error_of([&] { make_descriptor(*robot, parse_descriptor_kind("final_xy")); });
    EXPECT_THAT(message, HasSubstr("does not move in the x-y plane")) << name;
    EXPECT_THAT(message, HasSubstr("ant, humanoid")) << name;
  }
}

}  // namespace
}  // namespace mixme
