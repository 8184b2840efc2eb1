#include "mixme/experiment/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "../support/unique_temp_dir.h"
#include "mixme/archive/archive_factory.h"
#include "mixme/benchmarks/benchmark_tasks.h"
#include "mixme/core/error.h"
#include "mixme/emitter/method.h"
#include "mixme/robots/registry.h"
#include "mixme/robots/robot.h"

namespace mixme {
namespace {

TEST(ConfigTest, DefaultsFileThenSetInPrecedence) {
  const test_support::UniqueTempDir dir("config_test");
  const auto file = dir.file("c.yaml");
  std::ofstream(file) << "task: sphere\nbatch_size: 64\niterations: 7\n"
                         "archive:\n  type: grid\n  grid_shape: [10, 20]\n";
  ExperimentConfig cfg;
  EXPECT_EQ(cfg.batch_size, 128u);
  apply_config_file(file, &cfg);
  EXPECT_EQ(cfg.batch_size, 64u);
  EXPECT_EQ(cfg.iterations, 7u);
  apply_config_override("batch_size=555", &cfg);
  apply_config_override("archive.grid_shape=5,6", &cfg);
  validate_config(&cfg);
  EXPECT_EQ(cfg.batch_size, 555u);      // --set wins over the file
  EXPECT_EQ(cfg.iterations, 7u);        // the file wins over the default
  EXPECT_EQ(cfg.episode_length, 300u);  // default untouched
  EXPECT_EQ(cfg.archive_type, "grid");
  EXPECT_EQ(cfg.archive_grid_shape, (std::vector<std::uint64_t>{5, 6}));
}

TEST(ConfigTest, FlatAndNestedKeysAreTheSame) {
  ExperimentConfig a, b;
  apply_config_yaml("policy: {hidden: [16, 16]}\n", "t", &a);
  apply_config_yaml("policy.hidden: [16, 16]\n", "t", &b);
  EXPECT_EQ(a.policy_hidden, b.policy_hidden);
  EXPECT_EQ(a.policy_hidden, (std::vector<std::uint64_t>{16, 16}));
}

TEST(ConfigTest, TypeErrorsNameTheKey) {
  ExperimentConfig cfg;
  EXPECT_THAT(error_of([&] { apply_config_override("batch_size=abc", &cfg); }),
              HasSubstr("'batch_size'"));
  EXPECT_THAT(error_of([&] { apply_config_override("batch_size=-3", &cfg); }),
              HasSubstr("non-negative integer"));
  EXPECT_THAT(error_of([&] { apply_config_override("iso_sigma=fast", &cfg); }),
              HasSubstr("'iso_sigma'"));
  EXPECT_THAT(error_of([&] { apply_config_yaml("policy: {hidden: [8, x]}", "f.yaml", &cfg); }),
              AllOf(HasSubstr("'policy.hidden'"), HasSubstr("f.yaml")));
  EXPECT_THAT(error_of([&] { apply_config_override("contact_forces=maybe", &cfg); }),
              HasSubstr("'contact_forces'"));
  EXPECT_THAT(error_of([&] { apply_config_override("batch_size", &cfg); }), HasSubstr("key=value"));
  EXPECT_THAT(error_of([&] { apply_config_override("robot.integrator=rk45", &cfg); }),
              AllOf(HasSubstr("robot.integrator"), HasSubstr("default, euler, rk4, implicit")));
  apply_config_yaml("robot: {integrator: euler}", "f.yaml", &cfg);
  EXPECT_EQ(cfg.robot_integrator, "euler");
}

TEST(ConfigTest, UnknownKeyListsValidKeys) {
  ExperimentConfig cfg;
  const std::string msg = error_of([&] { apply_config_override("batchsize=3", &cfg); });
  EXPECT_THAT(msg, HasSubstr("unknown config key 'batchsize'"));
  EXPECT_THAT(msg, HasSubstr("batch_size"));
  EXPECT_THAT(msg, HasSubstr("archive.cvt_samples"));
  EXPECT_THAT(error_of([&] { apply_config_yaml("archive: {kind: grid}", "f", &cfg); }),
              HasSubstr("'archive.kind'"));
}

TEST(ConfigTest, ValidationNamesKeysAndChoices) {
  ExperimentConfig cfg;
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }), HasSubstr("no env or task"));
  cfg.task = "sphere";
  cfg.method = "greedy";
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }),
              AllOf(HasSubstr("greedy"), HasSubstr("mixme"), HasSubstr("naive")));
  cfg.method = "mixme";
  cfg.task = "cube";
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }),
              AllOf(HasSubstr("cube"), HasSubstr("sphere"), HasSubstr("rastrigin")));
  cfg.task = "";
  cfg.env = "spider";
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }),
              AllOf(HasSubstr("spider"), HasSubstr("ant"), HasSubstr("walker2d")));
  cfg.env = "ant";
  cfg.batch_size = 0;
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }), HasSubstr("batch_size"));
  cfg.batch_size = 8;
  cfg.archive_type = "hex";
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }), AllOf(HasSubstr("hex"), HasSubstr("cvt")));
}

// Each list of valid names exists once (registry, benchmarks, methods, tessellations,
// integrators); the config's messages and key help are built from those lists.
TEST(ConfigTest, ChoicesAndHelpComeFromTheOneListOfNames) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  cfg.archive_type = "hex";
  std::string msg = error_of([&] { validate_config(&cfg); });
  for (const std::string& type : tessellation_types()) EXPECT_THAT(msg, HasSubstr(type));
  EXPECT_THAT(msg, HasSubstr("auto"));
  for (const std::string& type : tessellation_types()) {
    EXPECT_THAT(config_key_help("archive.type"), HasSubstr(type));
  }
  for (const std::string& method : method_names()) {
    EXPECT_THAT(config_key_help("method"), HasSubstr(method));
  }
  for (const std::string& task : benchmark_task_names()) {
    EXPECT_THAT(config_key_help("task"), HasSubstr(task));
  }
  msg = error_of([&] { apply_config_override("robot.integrator=[rk4]", &cfg); });
  for (const std::string& name : integrator_names()) {
    EXPECT_THAT(config_key_help("robot.integrator"), HasSubstr(name));
    EXPECT_THAT(msg, HasSubstr(name));
  }
  cfg.archive_type = "auto";
  cfg.task = "";
  cfg.env = "spider";
  msg = error_of([&] { validate_config(&cfg); });
  for (const std::string& robot : robot_names()) EXPECT_THAT(msg, HasSubstr(robot));
}

TEST(ConfigTest, MixDefaultsFromMethodUnlessSet) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  cfg.method = "naive";
  validate_config(&cfg);
  EXPECT_DOUBLE_EQ(cfg.mix[0], 0.5);
  EXPECT_DOUBLE_EQ(cfg.mix[1], 0.5);
  EXPECT_DOUBLE_EQ(cfg.mix[2], 0.0);

  ExperimentConfig mixed;
  mixed.task = "sphere";
  apply_config_override("mix.isoline=1", &mixed);
  apply_config_override("mix.mutation=0", &mixed);
  validate_config(&mixed);
  EXPECT_EQ(mixed.mix[1], 1.0);
  EXPECT_EQ(mixed.mix[0], 0.0);
  EXPECT_EQ(mixed.mix[2], 0.0);  // unset shares are 0 once any share is given
}

TEST(ConfigTest, ResolvedYamlRoundTripsExactly) {
  ExperimentConfig cfg;
  cfg.env = "ant";  // contact_forces applies to ant only
  cfg.variation.iso_sigma = 0.1;
  cfg.variation.line_sigma = 1.0 / 3.0;
  cfg.archive_low = {0.0, -0.25};
  cfg.archive_high = {1.0, 2.5};
  cfg.policy_hidden = {32, 16};
  cfg.contact_forces = true;
  cfg.seed = 18446744073709551615ull;
  validate_config(&cfg);
  const std::string yaml = config_to_yaml(cfg);
  EXPECT_THAT(yaml, HasSubstr("archive:"));
  const ExperimentConfig back = config_from_yaml(yaml, "round trip");
  EXPECT_EQ(config_to_yaml(back), yaml);
  EXPECT_EQ(back.variation.line_sigma, 1.0 / 3.0);
  EXPECT_EQ(back.mix[2], cfg.mix[2]);
  EXPECT_EQ(back.seed, cfg.seed);
  EXPECT_EQ(back.archive_low, cfg.archive_low);
  EXPECT_TRUE(back.contact_forces);
  EXPECT_EQ(back.env, "ant");
  // Every key appears in the resolved file.
  for (const auto& key : config_keys()) {
    const auto leaf = key.substr(key.find('.') + 1);
    EXPECT_THAT(yaml, HasSubstr(leaf + ":")) << key;
  }
}

TEST(ConfigTest, DuplicateKeysAreRefusedInEverySpelling) {
  ExperimentConfig cfg;
  EXPECT_THAT(error_of([&] { apply_config_yaml("task: sphere\ntask: arm\n", "t", &cfg); }),
              HasSubstr("config key 'task' is given twice"));
  EXPECT_THAT(
      error_of([&] { apply_config_yaml("archive: {type: cvt}\narchive.type: grid\n", "t", &cfg); }),
      HasSubstr("'archive.type' is given twice"));
  EXPECT_THAT(
      error_of([&] { apply_config_yaml("archive.cells: 8\narchive:\n  cells: 9\n", "t", &cfg); }),
      HasSubstr("'archive.cells' is given twice"));
  EXPECT_THAT(error_of([&] {
                apply_config_yaml("archive: {type: grid}\narchive: {cells: 9}\n", "t", &cfg);
              }),
              HasSubstr("'archive' is given twice"));
  // Different keys of one group, nested and flat, are fine.
  ExperimentConfig ok;
  apply_config_yaml("archive: {type: cvt}\narchive.cells: 16\n", "t", &ok);
  EXPECT_EQ(ok.archive_type, "cvt");
  EXPECT_EQ(ok.archive_cells, 16u);
}

TEST(ConfigTest, NonScalarKeysAreInputErrors) {
  ExperimentConfig cfg;
  EXPECT_THAT(error_of([&] { apply_config_yaml("[a, b]: 1\n", "t", &cfg); }),
              HasSubstr("config keys must be names"));
  EXPECT_THAT(error_of([&] { apply_config_yaml("archive: {{a: 1}: 2}\n", "t", &cfg); }),
              HasSubstr("under 'archive.'"));
}

TEST(ConfigTest, ConfigFileMustBeAFile) {
  const test_support::UniqueTempDir dir("config_dir_test");
  ExperimentConfig cfg;
  EXPECT_THAT(error_of([&] { apply_config_file(dir.str(), &cfg); }), HasSubstr("is a folder"));
  EXPECT_THAT(error_of([&] { apply_config_file(dir.file("missing.yaml"), &cfg); }),
              HasSubstr("does not exist"));
}

TEST(ConfigTest, MemoryLimitIsASize) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  apply_config_override("memory_limit=512M", &cfg);
  validate_config(&cfg);
  EXPECT_EQ(cfg.memory_limit, "512M");
  apply_config_override("memory_limit=lots", &cfg);
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }), HasSubstr("not a memory size"));
}

}  // namespace
}  // namespace mixme
