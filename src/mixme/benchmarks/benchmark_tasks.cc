#include "mixme/benchmarks/benchmark_tasks.h"

#include <cmath>
#include <numbers>
#include <string>

#include "mixme/benchmarks/functions.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

enum class Kind { kSphere, kRastrigin, kArm };

class BenchmarkEvaluator : public Evaluator {
 public:
  BenchmarkEvaluator(Kind kind, double link_length) : kind_(kind), link_length_(link_length) {}

  void evaluate(const TeamBatch& teams, const EvaluationKey& /*key*/, Evaluations* out) override {
    out->resize(teams.size(), 2);
    const std::size_t n = teams.layout().total();
    if (kind_ == Kind::kSphere) {  // the teams of a TeamBatch are contiguous
      if (teams.size() > 0) {
        sphere_objective_and_projection_many(teams.team(0), n, teams.size(), out->fitness.data(),
                                             out->descriptor(0));
      }
      return;
    }
    for (std::size_t b = 0; b < teams.size(); ++b) {
      const Gene* x = teams.team(b);
      double* d = out->descriptor(b);
      switch (kind_) {
        case Kind::kSphere:
          out->fitness[b] = sphere_objective_and_projection(x, n, d);
          break;
        case Kind::kRastrigin:
          out->fitness[b] = normalised_objective(rastrigin_cost(x, n), worst_);
          linear_projection(x, n, d);
          break;
        case Kind::kArm:
          out->fitness[b] = arm_fitness(x, n);
          arm_end_effector(x, n, link_length_, d);
          break;
      }
    }
  }

  void set_rastrigin_worst(double worst) { worst_ = worst; }

 private:
  Kind kind_;
  double link_length_;
  double worst_ = 1.0;
};

class BenchmarkTask : public Task {
 public:
  BenchmarkTask(Kind kind, const std::string& name, const BenchmarkOptions& options)
      : kind_(kind), options_(options), evaluator_(kind, options.link_length) {
    const std::size_t n = options.dimension;
    spec_.name = name;
    spec_.layout = split_layout(n, options.num_agents);
    spec_.descriptor_dim = 2;
    const double bound = kind == Kind::kArm ? static_cast<double>(n) * options.link_length
                                            : linear_projection_bound(n);
    spec_.descriptor_low = {-bound, -bound};
    spec_.descriptor_high = {bound, bound};
    spec_.qd_offset = kind == Kind::kArm ? std::numbers::pi * std::numbers::pi : 0.0;
    if (kind == Kind::kRastrigin) evaluator_.set_rastrigin_worst(rastrigin_worst_cost(n));
  }

  const TaskSpec& spec() const override { return spec_; }

  void initialise(TeamBatch* teams, std::uint64_t seed) const override {
    const std::size_t n = spec_.layout.total();
    for (std::size_t b = 0; b < teams->size(); ++b) {
      Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, b);
      Gene* x = teams->team(b);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = kind_ == Kind::kArm
                   ? static_cast<Gene>(rng.uniform(-std::numbers::pi, std::numbers::pi))
                   : static_cast<Gene>(options_.init_sigma * rng.normal());
      }
    }
  }

  Evaluator& evaluator() override { return evaluator_; }

 private:
  Kind kind_;
  BenchmarkOptions options_;
  TaskSpec spec_;
  BenchmarkEvaluator evaluator_;
};

}  // namespace

std::vector<std::string> benchmark_task_names() { return {"sphere", "rastrigin", "arm"}; }

TeamLayout split_layout(std::size_t n, std::size_t k) {
  std::vector<std::size_t> sizes(k, n / k);
  for (std::size_t i = 0; i < n % k; ++i) ++sizes[i];
  return TeamLayout(std::move(sizes));
}

std::unique_ptr<Task> make_benchmark_task(const std::string& name,
                                          const BenchmarkOptions& options) {
  Kind kind;
  if (name == "sphere") {
    kind = Kind::kSphere;
  } else if (name == "rastrigin") {
    kind = Kind::kRastrigin;
  } else if (name == "arm") {
    kind = Kind::kArm;
  } else {
    fail_unknown("benchmark task", name, benchmark_task_names());
  }
  BenchmarkOptions o = options;
  if (o.dimension == 0) o.dimension = kind == Kind::kArm ? 12 : 100;
  const std::size_t min_dim = kind == Kind::kArm ? 1 : 2;
  if (o.dimension < min_dim) {
    throw InputError("dimension = " + std::to_string(o.dimension) + " is invalid for " + name +
                     " (must be >= " + std::to_string(min_dim) + ")");
  }
  if (o.num_agents == 0 || o.num_agents > o.dimension) {
    throw InputError("num_agents = " + std::to_string(o.num_agents) +
                     " is invalid (must be in [1, dimension = " + std::to_string(o.dimension) +
                     "])");
  }
  if (!std::isfinite(o.init_sigma) || o.init_sigma < 0.0) {
    throw InputError("init_sigma = " + std::to_string(o.init_sigma) +
                     " is invalid (must be finite and >= 0)");
  }
  if (!std::isfinite(o.link_length) || o.link_length <= 0.0) {
    throw InputError("link_length = " + std::to_string(o.link_length) +
                     " is invalid (must be finite and > 0)");
  }
  return std::make_unique<BenchmarkTask>(kind, name, o);
}

}  // namespace mixme
