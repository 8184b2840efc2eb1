#pragma once
// In-process benchmark tasks: "sphere", "rastrigin" (linear projection, 2-D descriptor) and
// "arm" (planar arm repertoire). Each has its own single-thread evaluator; evaluation is
// deterministic and ignores the EvaluationKey.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mixme/core/task.h"

namespace mixme {

struct BenchmarkOptions {
  // Genes (for arm: joints). 0: the task default, 100 for sphere/rastrigin, 12 for arm.
  std::size_t dimension = 0;
  // The genes are split into this many contiguous agents (sizes differ by at most one), so
  // the multi-agent methods can run on benchmarks too.
  std::size_t num_agents = 1;
  // sphere/rastrigin initial teams: x0 = 0 plus N(0, init_sigma^2) per gene, as pyribs'
  // IsoLineEmitter seeds an empty archive (its default iso_sigma is 0.01).
  double init_sigma = 0.01;
  // arm: length of every link. Initial angles are uniform in [-pi, pi].
  double link_length = 1.0;
};

// Default archive of every benchmark: a 100 x 100 grid over
// [spec.descriptor_low, spec.descriptor_high] (sphere/rastrigin: [-5.12 n/2, 5.12 n/2]^2;
// arm: [-joints * link, joints * link]^2). Arm has qd_offset pi^2 (fitness >= -pi^2);
// sphere/rastrigin 0 (objective in [0, 100] inside the domain).
inline constexpr std::size_t kBenchmarkGridCells = 100;

std::vector<std::string> benchmark_task_names();  // {"sphere", "rastrigin", "arm"}
// Throws InputError for an unknown name (listing the valid ones) or invalid options
// (naming "dimension", "num_agents", "init_sigma" or "link_length").
std::unique_ptr<Task> make_benchmark_task(const std::string& name,
                                          const BenchmarkOptions& options = {});

// n genes split into k contiguous agents, sizes differing by at most one (earlier larger).
TeamLayout split_layout(std::size_t n, std::size_t k);

}  // namespace mixme
