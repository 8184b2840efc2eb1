// The test-only robot (tiny_robot.cc), operator (uniform_crossover_operator.cc) and
// descriptor (mean_height_descriptor.cc), each added by docs/EXTENDING.md's steps alone,
// reach every list users see and train through the normal config route (config -> task ->
// run folder). The generic suites (robot_properties_test.cc, descriptor_test.cc,
// operator_table_test.cc) are compiled into this binary too and cover them as the guide says
// they do. A stale step of the guide fails here.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/input_error.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/train.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/registry.h"
#include "mixme/robots/summary.h"
#include "mixme/rollout/episode_runner.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using test_support::error_of;
using ::testing::Contains;
using ::testing::HasSubstr;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ExperimentConfig small_config(const std::string& yaml) {
  return config_from_yaml(yaml +
                              "batch_size: 8\niterations: 3\nepisode_length: 40\n"
                              "policy:\n  hidden: [4]\narchive:\n  cells: 8\n"
                              "  cvt_samples: 400\nthreads: 1\nseed: 3\n",
                          "extending test");
}

TEST(ExtendingTest, TheTestOnlyPartsAreInEveryList) {
  EXPECT_THAT(robot_names(), Contains("tiny"));
  EXPECT_THAT(operator_names(), Contains("uniform"));
  EXPECT_THAT(config_key_help("mix.uniform"), HasSubstr("uniform team crossover"));
  EXPECT_THAT(error_of([] { small_config("env: tiny\nmethod: single\nmix.uniform: 1\n"); }),
              HasSubstr("mix.uniform"));
  EXPECT_THAT(descriptor_kind_names(), Contains("mean_torso_height"));
  // The config's help and errors.
  EXPECT_THAT(config_key_help("descriptor"), HasSubstr("mean_torso_height ("));
  EXPECT_THAT(error_of([] { small_config("env: tiny\ndescriptor: height\n"); }),
              HasSubstr("mean_torso_height"));
  EXPECT_THAT(error_of([] { small_config("env: tinyy\n"); }), HasSubstr("tiny"));
  // `mixme envs`: a row for the robot, the descriptor in its column and in the footer.
  const std::string table = format_robot_table(robot_summaries());
  EXPECT_THAT(table, HasSubstr("tiny "));
  EXPECT_THAT(table, HasSubstr("left_foot,right_foot"));
  EXPECT_THAT(table, HasSubstr("feet_contact,final_xy,mean_torso_height"));
  EXPECT_THAT(table, HasSubstr("mean_torso_height = the torso's height"));
  // The robot list inside another descriptor's error: tiny slides in x and y.
  EXPECT_THAT(robots_providing(parse_descriptor_kind("final_xy")), Contains("tiny"));
  EXPECT_THAT(
      error_of([] { make_descriptor(*make_robot("hopper"), parse_descriptor_kind("final_xy")); }),
      HasSubstr("tiny"));
}

// The runner keeps the descriptor's state: the mean of the initial and every later torso
// height, bit for bit against the same sum taken by hand.
TEST(ExtendingTest, TheRunnerComputesTheTestOnlyDescriptor) {
  const auto robot = make_robot("tiny");
  const Descriptor descriptor = make_descriptor(*robot, parse_descriptor_kind("mean_torso_height"));
  ASSERT_EQ(descriptor.dim(), 1u);
  EpisodeRunner runner(*robot, descriptor);
  Rng rng = Rng::stream(4, Purpose::kEnvReset, 0, 0);
  runner.reset(rng);
  const int body = robot->main_body();
  double sum = runner.data()->xpos[3 * body + 2];
  double count = 1.0;
  std::vector<double> action(robot->num_actuators());
  for (int t = 0; t < 30; ++t) {
    for (std::size_t a = 0; a < action.size(); ++a) action[a] = std::sin(0.3 * t + a);
    ASSERT_FALSE(runner.step(action.data()).diverged);
    sum += runner.data()->xpos[3 * body + 2];
    count += 1.0;
  }
  double value = -1.0;
  runner.write_descriptor(&value);
  EXPECT_EQ(value, std::clamp(sum / count, 0.0, 2.0));
  EXPECT_GT(value, 0.05);  // the torso stands on its legs
}

// config -> task -> a run folder, for the test-only robot with the default descriptor, the
// test-only descriptor on a built-in robot and both together.
TEST(ExtendingTest, TrainsThroughTheConfig) {
  const test_support::UniqueTempDir root("extending");
  struct Case {
    std::string yaml;
    std::size_t dim;
    double low, high;
  };
  const std::vector<Case> cases = {
      {"env: tiny\nmethod: mixme\n", 2, 0.0, 1.0},
      {"env: hopper\nmethod: naive\ndescriptor: mean_torso_height\n", 1, 0.0, 2.0},
      {"env: tiny\nmethod: single\ndescriptor: mean_torso_height\n", 1, 0.0, 2.0},
      {"env: tiny\nmethod: mixme\ndescriptor: final_xy\nreward: omni\n", 2, -30.0, 30.0},
      {"env: hopper\nmix:\n  uniform: 1\n  mutation: 1\n", 1, 0.0, 1.0},
      {"env: tiny\ndescriptor: mean_torso_height\nmix:\n  uniform: 1\n", 1, 0.0, 2.0},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const ExperimentConfig cfg = small_config(cases[k].yaml);
    const TrainResult r =
        train_new_run(cfg, (root.path() / std::to_string(k)).string(), {.quiet = true});
    EXPECT_EQ(r.status, RunStatus::kFinished) << cases[k].yaml;
    EXPECT_EQ(r.iteration, 3u);
    EXPECT_THAT(read_text(root.path() / std::to_string(k) / "config.yaml"), HasSubstr(cfg.env));
    Experiment e = build_experiment(cfg);
    ASSERT_EQ(e.task->spec().descriptor_dim, cases[k].dim) << cases[k].yaml;
    for (std::size_t d = 0; d < cases[k].dim; ++d) {
      EXPECT_EQ(e.task->spec().descriptor_low[d], cases[k].low);
      EXPECT_EQ(e.task->spec().descriptor_high[d], cases[k].high);
    }
    EXPECT_GT(r.last.stats.num_elites, 0u) << cases[k].yaml;
    // The operator's share reaches the batch split and the metrics.
    const std::string header = read_text(root.path() / std::to_string(k) / "metrics.csv");
    const bool uniform = cases[k].yaml.find("uniform") != std::string::npos;
    EXPECT_EQ(header.find("emitted_uniform") != std::string::npos, uniform) << cases[k].yaml;
    if (uniform) EXPECT_GT(r.last.emitted[parse_operator("uniform")], 0u);
  }
}

// Every file docs/EXTENDING.md names exists (templates such as <name> aside), and it names
// the test-only parts as its worked examples.
TEST(ExtendingGuide, NamesOnlyFilesThatExist) {
  const fs::path source(MIXME_SOURCE_DIR);
  const std::string guide = read_text(source / "docs" / "EXTENDING.md");
  ASSERT_FALSE(guide.empty());
  const std::regex path_re(R"((?:src|tests|docs|python|configs|models)/[A-Za-z0-9_./{},<>-]+)");
  std::set<std::string> checked;
  for (auto it = std::sregex_iterator(guide.begin(), guide.end(), path_re);
       it != std::sregex_iterator(); ++it) {
    std::string path = it->str();
    while (!path.empty() && (path.back() == '.' || path.back() == ',')) path.pop_back();
    if (path.find('<') != std::string::npos) continue;  // a template: <name>.cc
    // "x.{h,cc}" names x.h and x.cc.
    std::vector<std::string> paths = {path};
    if (const auto brace = path.find(".{"); brace != std::string::npos) {
      const std::string stem = path.substr(0, brace);
      const std::string exts = path.substr(brace + 2, path.find('}') - brace - 2);
      paths.clear();
      std::stringstream s(exts);
      for (std::string ext; std::getline(s, ext, ',');) paths.push_back(stem + "." + ext);
    }
    for (const std::string& p : paths) {
      if (!checked.insert(p).second) continue;
      EXPECT_TRUE(fs::exists(source / p)) << "docs/EXTENDING.md names " << p;
    }
  }
  for (const char* example :
       {"tests/extending/tiny_robot.cc", "tests/extending/uniform_crossover_operator.cc",
        "tests/extending/mean_height_descriptor.cc"}) {
    EXPECT_NE(guide.find(example), std::string::npos)
        << "docs/EXTENDING.md does not cite " << example;
  }
}

}  // namespace
}  // namespace mixme
