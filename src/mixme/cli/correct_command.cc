// `mixme correct`: the corrected metrics of a run's archive (corrected_metrics.h): every elite
// re-evaluated K times and re-inserted with its median fitness and mean descriptor into an
// empty archive of the same cells. Prints archived and corrected metrics side by side and
// writes <run>/corrected.json (or --out).

#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/experiment/corrected_metrics.h"
#include "mixme/experiment/run_folder.h"

namespace mixme::cli {
namespace {

struct CorrectCommand {
  StoredRunOptions stored{8};
  double max_step_share = 0.0;  // 0 = no budget
  std::string out;              // default <run>/corrected.json
  bool force = false;
};

void run_correct(const CorrectCommand& c) {
  const std::string out = c.out.empty() ? c.stored.run + "/corrected.json" : c.out;
  if (!c.out.empty()) check_output_file(out, c.force, "--out");
  const StoredRun run = load_stored_run(c.stored);
  const CorrectedMetrics m = corrected_metrics(
      run, c.stored.episodes, c.stored.seed.value_or(kCorrectionSeed), c.max_step_share);
  std::printf(
      "%s: %s, method %s, iteration %llu; %d episodes per elite (of %d asked), seed %llu, "
      "%llu control steps\n",
      c.stored.run.c_str(), run.config.target().c_str(), run.config.method.c_str(),
      static_cast<unsigned long long>(run.checkpoint.iteration), m.episodes, m.max_episodes,
      static_cast<unsigned long long>(m.seed), static_cast<unsigned long long>(m.env_steps));
  std::printf("%-14s %16s %16s\n", "", "archived", "corrected");
  auto row = [](const char* name, double a, double b) {
    std::printf("%-14s %16.6g %16.6g\n", name, a, b);
  };
  row("qd_score", m.archived.qd_score, m.corrected.qd_score);
  row("qd_score_raw", m.archived.qd_score_raw, m.corrected.qd_score_raw);
  row("coverage", m.archived.coverage, m.corrected.coverage);
  row("max_fitness", m.archived.max_fitness, m.corrected.max_fitness);
  row("mean_fitness", m.archived.mean_fitness, m.corrected.mean_fitness);
  row("num_elites", static_cast<double>(m.archived.num_elites),
      static_cast<double>(m.corrected.num_elites));
  if (m.diverged_elites) std::printf("%zu elites diverged (not re-inserted)\n", m.diverged_elites);
  write_output_file(out, corrected_metrics_json(m));
}

}  // namespace

void add_correct_options(CLI::App* cmd) {
  CorrectCommand* c = bind_command(cmd, run_correct);
  add_stored_run_options(cmd, &c->stored, "re-evaluations per elite (K)", 100000,
                         std::to_string(kCorrectionSeed));
  cmd->add_option("--max-step-share", c->max_step_share,
                  "hold the re-evaluation to this share of the run's training steps (K lowered, "
                  "at least 1); 0 = no limit")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  add_output_file_options(cmd, "--out", &c->out,
                          "write the JSON here instead of <run>/corrected.json", &c->force);
}

}  // namespace mixme::cli
