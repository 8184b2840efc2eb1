// Uses the installed library: a config parsed and validated, the Hopper task built from it,
// two random teams scored by the rollout engine. Prints "consumer ok" and the numbers.

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"

int main() {
  setenv("MIXME_MODELS", MIXME_MODELS_DIR, 1);  // the installed models
  mixme::ExperimentConfig cfg = mixme::config_from_yaml(
      "env: hopper\nepisode_length: 20\npolicy: {hidden: [8]}\nthreads: 1\n", "consumer");
  std::unique_ptr<mixme::Task> task = mixme::make_task(cfg);
  mixme::TeamBatch teams(task->spec().layout, 2);
  task->initialise(&teams, 1);
  mixme::Evaluations evals;
  task->evaluator().evaluate(teams, {1, 0, 0}, &evals);
  std::printf("task %s, %zu genes, fitness %.6f %.6f\n", task->spec().name.c_str(),
              task->spec().layout.total(), evals.fitness[0], evals.fitness[1]);
  try {
    mixme::apply_config_override("nosuch=1", &cfg);
    return 1;
  } catch (const mixme::InputError& e) {
    std::printf("InputError as expected: %s\n", e.what());
  }
  std::printf("consumer ok\n");
  return 0;
}
