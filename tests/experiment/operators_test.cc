// The operator table seen from the experiment: mix.<name> and parameter keys, their checks,
// the metrics.csv columns, and whole runs with the operators added through the table.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using ::testing::Not;

ExperimentConfig sphere(std::initializer_list<const char*> sets) {
  ExperimentConfig cfg;
  cfg.task = "sphere";
  cfg.dimension = 12;
  cfg.batch_size = 32;
  cfg.iterations = 6;
  cfg.seed = 3;
  cfg.archive_grid_shape = {10, 10};
  for (const char* s : sets) apply_config_override(s, &cfg);
  validate_config(&cfg);
  return cfg;
}

TEST(OperatorConfig, EveryOperatorHasItsMixKeyAndParameterKeys) {
  const auto& keys = config_keys();
  for (const OperatorDef* def : kOperatorTable) {
    const std::string mix = std::string("mix.") + def->name;
    EXPECT_NE(std::find(keys.begin(), keys.end(), mix), keys.end()) << mix;
    EXPECT_FALSE(config_key_help(mix).empty());
    for (const OperatorParam& p : def->params) {
      EXPECT_NE(std::find(keys.begin(), keys.end(), p.key), keys.end()) << p.key;
      EXPECT_THAT(config_key_help(p.key), HasSubstr(range_text(p)));
    }
  }
  // The resolved config lists them; new operators default to 0 for every method.
  for (const char* method : {"single", "naive", "mixme"}) {
    ExperimentConfig cfg;
    cfg.task = "sphere";
    cfg.method = method;
    validate_config(&cfg);
    EXPECT_EQ(cfg.mix[parse_operator("gaussian")], 0.0) << method;
    EXPECT_EQ(cfg.mix[parse_operator("sbx")], 0.0) << method;
    const std::string yaml = config_to_yaml(cfg);
    EXPECT_THAT(yaml, HasSubstr("gaussian:"));
    EXPECT_THAT(yaml, HasSubstr("sbx:"));
    EXPECT_EQ(config_to_yaml(config_from_yaml(yaml, "round trip")), yaml);
  }
}

TEST(OperatorConfig, SetGaussianShareAndSigma) {
  const ExperimentConfig cfg = sphere({"mix.gaussian=1", "gaussian.sigma=0.02"});
  EXPECT_EQ(cfg.mix[parse_operator("gaussian")], 1.0);
  EXPECT_EQ(cfg.variation.gaussian_sigma, 0.02);
  for (std::size_t k = 0; k < kNumOperators; ++k) {
    if (k != parse_operator("gaussian")) EXPECT_EQ(cfg.mix[k], 0.0) << operator_name(k);
  }
  const Emitter e = make_emitter(cfg);
  EXPECT_EQ(e.split(10)[parse_operator("gaussian")], 10u);
}

TEST(OperatorConfig, BadValuesNameTheKeyAndTheValidRange) {
  ExperimentConfig cfg = sphere({});
  apply_config_override("gaussian.sigma=-0.5", &cfg);
  std::string msg = error_of([&] { validate_config(&cfg); });
  EXPECT_THAT(msg, HasSubstr("'gaussian.sigma'"));
  EXPECT_THAT(msg, HasSubstr("[0, inf)"));

  cfg = sphere({});
  apply_config_override("sbx.rate=1.5", &cfg);
  msg = error_of([&] { validate_config(&cfg); });
  EXPECT_THAT(msg, HasSubstr("'sbx.rate'"));
  EXPECT_THAT(msg, HasSubstr("[0, 1]"));

  cfg = sphere({});
  EXPECT_THAT(error_of([&] { apply_config_override("gaussian.sigma=wide", &cfg); }),
              HasSubstr("'gaussian.sigma'"));
  EXPECT_THAT(error_of([&] { apply_config_override("mix.cmaes=1", &cfg); }),
              AllOf(HasSubstr("unknown config key 'mix.cmaes'"), HasSubstr("mix.gaussian")));
  cfg = sphere({});
  apply_config_override("mix.sbx=-1", &cfg);
  EXPECT_THAT(error_of([&] { validate_config(&cfg); }), HasSubstr("'mix.sbx'"));
}

TEST(OperatorConfig, ConfigWithoutTheNewKeysStillReads) {
  // A config.yaml written before Gaussian mutation and SBX: the three shares are given, so
  // the new ones resolve to 0 and the emitter splits as before.
  const ExperimentConfig cfg = config_from_yaml(
      "task: sphere\nmethod: mixme\nmix: {mutation: 0.25, isoline: 0.5, crossover: 0.25}\n",
      "old config");
  EXPECT_EQ(cfg.mix[3], 0.0);
  EXPECT_EQ(cfg.mix[4], 0.0);
  EXPECT_EQ(metrics_operators(cfg), legacy_metrics_operators());
}

TEST(OperatorMetrics, ColumnsDeriveFromTheTable) {
  // The paper's three keep the historical header exactly.
  EXPECT_EQ(metrics_csv_header(),
            "iteration,evaluations,env_steps,wall_time,qd_score,qd_score_raw,coverage,"
            "max_fitness,mean_fitness,num_elites,emitted_mutation,emitted_isoline,"
            "emitted_crossover,added_mutation,added_isoline,added_crossover,added_total");
  EXPECT_EQ(metrics_csv_header(metrics_operators(sphere({}))), metrics_csv_header());
  // Any other operator gets its two columns once it has a share.
  for (std::size_t k = 3; k < kNumOperators; ++k) {
    const std::string name = operator_name(k);
    ExperimentConfig cfg = sphere({});
    cfg.mix[k] = 0.5;
    const std::string header = metrics_csv_header(metrics_operators(cfg));
    EXPECT_THAT(header, HasSubstr("emitted_crossover,emitted_" + name + ",added_mutation"));
    EXPECT_THAT(header, HasSubstr("added_crossover,added_" + name + ",added_total"));
    EXPECT_THAT(metrics_csv_header(), Not(HasSubstr(name)));
  }
}

TEST(OperatorRuns, SphereTrainsWithGaussianAndSbxAndResumesBitForBit) {
  const test_support::UniqueTempDir root("operators");
  const ExperimentConfig cfg =
      sphere({"mix.gaussian=1", "mix.sbx=1", "mix.isoline=1", "gaussian.sigma=0.05"});
  const fs::path whole = root.path() / "whole";
  const TrainResult r = train_new_run(cfg, whole.string(), {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  const auto g = parse_operator("gaussian"), s = parse_operator("sbx");
  EXPECT_EQ(r.last.emitted[g] + r.last.emitted[s] + r.last.emitted[1], 32u);
  EXPECT_GT(r.last.emitted[g], 0u);
  EXPECT_GT(r.last.emitted[s], 0u);
  const std::string metrics = read_text(whole / "metrics.csv");
  const std::string header = metrics.substr(0, metrics.find('\n'));
  EXPECT_EQ(header, metrics_csv_header(metrics_operators(cfg)));
  EXPECT_THAT(header, HasSubstr("emitted_gaussian,emitted_sbx"));
  EXPECT_THAT(read_text(whole / "config.yaml"), HasSubstr("sigma: 0.05"));

  // Stopping at 3 and resuming gives the same metrics rows (wall time aside) and archive.
  ExperimentConfig short_cfg = cfg;
  short_cfg.iterations = 3;
  const fs::path parts = root.path() / "parts";
  train_new_run(short_cfg, parts.string(), {.quiet = true});
  const TrainResult resumed = resume_run(parts.string(), {"iterations=6"}, {.quiet = true});
  EXPECT_EQ(resumed.status, RunStatus::kFinished);
  EXPECT_EQ(resumed.last.stats.qd_score, r.last.stats.qd_score);
  EXPECT_EQ(resumed.last.added, r.last.added);
  auto strip_time = [](const std::string& text) {
    std::stringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
      std::size_t a = 0;
      for (int i = 0; i < 3; ++i) a = line.find(',', a) + 1;
      out += line.substr(0, a) + line.substr(line.find(',', a) + 1) + "\n";
    }
    return out;
  };
  EXPECT_EQ(strip_time(read_text(parts / "metrics.csv")), strip_time(metrics));
}

}  // namespace
}  // namespace mixme
