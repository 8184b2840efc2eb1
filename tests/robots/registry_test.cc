#include "mixme/robots/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "fixture_robot.h"
#include "mixme/core/error.h"
#include "mixme/robots/model_path.h"
#include "mixme/robots/summary.h"

namespace mixme {
namespace {

// The paper's five robots first, then the many-agent ones; a robot added later is appended.
TEST(Registry, NamesTheRobots) {
  const std::vector<std::string> names = robot_names();
  ASSERT_GE(names.size(), 7u);
  EXPECT_THAT(std::vector<std::string>(names.begin(), names.begin() + 7),
              ElementsAre("ant", "halfcheetah", "hopper", "walker2d", "humanoid",
                          "manyagent_swimmer", "manyagent_ant"));
  EXPECT_TRUE(sized_robot_examples("ant").empty());
  EXPECT_TRUE(sized_robot_examples("no_such_robot").empty());
  EXPECT_EQ(sized_robot_examples("manyagent_swimmer").front(), "10x2");
  EXPECT_EQ(sized_robot_examples("manyagent_ant").front(), "2x3");
}

TEST(Registry, UnknownRobotListsValidNames) {
  EXPECT_THAT(error_of([&] { make_robot("cheetah"); }),
              AllOf(HasSubstr("'cheetah'"), HasSubstr(join_choices(robot_names()))));
}

TEST(Registry, ANameIsRegisteredOnce) {
  EXPECT_THROW(register_robot({"ant", nullptr}), std::logic_error);
}

TEST(Registry, MakesEveryRobotByName) {
  for (const std::string& name : robot_names()) {
    const auto robot = make_robot(name);
    EXPECT_EQ(robot->name(), name);
    EXPECT_GT(robot->num_actuators(), 0);
    EXPECT_GE(robot->event_names().size(), 1u);
    EXPECT_LT(robot->min_reward_per_step(), 0.0) << name;
  }
}

TEST(Summary, DescribesEveryRobot) {
  const auto summaries = robot_summaries();
  // The seven robots first (five sizes of each many-agent one); a robot added later follows.
  ASSERT_GE(summaries.size(), 5u + 5u + 5u);
  const RobotSummary& ant = summaries[0];
  EXPECT_EQ(ant.name, "ant");
  EXPECT_EQ(ant.default_partition, "4x2");
  EXPECT_THAT(ant.agent_obs_sizes, ElementsAre(18, 18, 18, 18));
  EXPECT_THAT(ant.agent_act_sizes, ElementsAre(2, 2, 2, 2));
  EXPECT_EQ(ant.full_obs_size, 27);
  EXPECT_EQ(ant.num_actuators, 8);
  EXPECT_EQ(ant.descriptor.size(), 4u);
  const std::vector<size_t> dims = {4, 2, 1, 2, 2, 10, 2, 4, 8, 16, 12, 4, 8, 8, 16};
  const std::vector<size_t> feet = {4, 2, 1, 2, 2, 0, 0, 0, 0, 0, 12, 4, 8, 8, 16};
  for (size_t i = 0; i < dims.size(); ++i) {
    EXPECT_EQ(summaries[i].descriptor.size(), dims[i]) << summaries[i].name;
    EXPECT_EQ(summaries[i].feet.size(), feet[i]) << summaries[i].name;
    EXPECT_GT(summaries[i].qd_offset_per_step, 0.0);
  }
  EXPECT_EQ(summaries[5].name, "manyagent_swimmer");
  EXPECT_EQ(summaries[5].default_partition, "10x2");
  EXPECT_TRUE(summaries[5].sized);
  EXPECT_EQ(summaries[9].default_partition, "16x1");
  EXPECT_THAT(summaries[9].agent_act_sizes, ::testing::Each(1));
  const std::string table = format_robot_table(summaries, 300);
  for (const auto& s : summaries) EXPECT_THAT(table, HasSubstr(s.name));
  EXPECT_THAT(table, HasSubstr("18,18,18,18"));
  EXPECT_THAT(table, HasSubstr("242,170"));
  EXPECT_THAT(table, HasSubstr("offset/300"));
  EXPECT_THAT(table, HasSubstr("front_left_foot"));
  EXPECT_THAT(table, HasSubstr("16 x bends_left"));
  EXPECT_THAT(table, HasSubstr("manyagent_ant partitions: any AxS"));
}

TEST(ModelPath, MissingFileListsSearchedPlaces) {
  testing_fixture::ScopedModelsDir models;
  const std::string what = error_of([] { find_model_file("no_such_robot.xml"); });
  EXPECT_THAT(what, HasSubstr("no_such_robot.xml"));
  EXPECT_THAT(what, HasSubstr(std::filesystem::path(models.dir()).lexically_normal().string()));
  EXPECT_THAT(what, HasSubstr("share/mixme/models"));
  EXPECT_THAT(what, HasSubstr(std::string(MIXME_SOURCE_DIR) + "/models"));
  EXPECT_THAT(what, HasSubstr("MIXME_MODELS"));
}

TEST(ModelPath, EnvironmentFolderWinsThenSourceTree) {
  {
    testing_fixture::ScopedModelsDir models;
    const std::string found = find_model_file("mixme_fixture.xml");
    EXPECT_EQ(std::filesystem::path(found),
              std::filesystem::absolute(std::filesystem::path(models.dir()) / "mixme_fixture.xml")
                  .lexically_normal());
  }
  const char* old = std::getenv("MIXME_MODELS");
  const std::string saved = old ? old : "";
  unsetenv("MIXME_MODELS");
  const std::string ant = find_model_file("ant.xml");
  if (!saved.empty()) setenv("MIXME_MODELS", saved.c_str(), 1);
  EXPECT_TRUE(std::filesystem::is_regular_file(ant));
  EXPECT_THAT(ant, HasSubstr("models/ant.xml"));
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

TEST(Integrator, DefaultKeepsTheModelAndTheOthersSetMujocosIntegrator) {
  EXPECT_EQ(make_robot("ant")->model()->opt.integrator, mjINT_RK4);
  EXPECT_EQ(make_robot("humanoid")->model()->opt.integrator, mjINT_RK4);
  EXPECT_EQ(make_robot("hopper")->model()->opt.integrator, mjINT_RK4);
  EXPECT_EQ(make_robot("walker2d")->model()->opt.integrator, mjINT_RK4);
  EXPECT_EQ(make_robot("halfcheetah")->model()->opt.integrator, mjINT_EULER);
  const std::pair<const char*, int> cases[] = {
      {"euler", mjINT_EULER}, {"rk4", mjINT_RK4}, {"implicit", mjINT_IMPLICIT}};
  for (const auto& [name, value] : cases) {
    RobotOptions options;
    options.integrator = parse_integrator(name);
    EXPECT_EQ(integrator_name(options.integrator), std::string(name));
    EXPECT_EQ(make_robot("ant", options)->model()->opt.integrator, value) << name;
    EXPECT_EQ(make_robot("hopper", options)->model()->opt.integrator, value) << name;
  }
}

TEST(Integrator, UnknownNameListsTheChoices) {
  EXPECT_THAT(error_of([&] { parse_integrator("rk45"); }),
              AllOf(HasSubstr("robot.integrator"), HasSubstr("default, euler, rk4, implicit")));
}

}  // namespace
}  // namespace mixme
