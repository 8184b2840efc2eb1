#include "mixme/benchmarks/benchmark_tasks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "../support/input_error.h"
#include "mixme/benchmarks/functions.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

using test_support::error_of;
using ::testing::AllOf;
using ::testing::HasSubstr;

Evaluations evaluate_one(Task& task, const std::vector<Gene>& genes) {
  TeamBatch batch(task.spec().layout, 1);
  std::copy(genes.begin(), genes.end(), batch.team(0));
  Evaluations out;
  task.evaluator().evaluate(batch, {}, &out);
  return out;
}

TEST(LinearProjection, SphereIsHundredAtTheOptimumAndZeroAtTheCorner) {
  auto task = make_benchmark_task("sphere");
  EXPECT_EQ(task->spec().layout.total(), 100u);
  auto at_opt = evaluate_one(*task, std::vector<Gene>(100, 2.048f));
  EXPECT_NEAR(at_opt.fitness[0], 100.0, 1e-9);
  // Descriptor at the optimum: 50 * 2.048 on each half.
  EXPECT_NEAR(at_opt.descriptor(0)[0], 50 * 2.048, 1e-4);
  EXPECT_NEAR(at_opt.descriptor(0)[1], 50 * 2.048, 1e-4);
  auto at_corner = evaluate_one(*task, std::vector<Gene>(100, -5.12f));
  EXPECT_NEAR(at_corner.fitness[0], 0.0, 1e-5);
  // x = 0: cost 100 * 2.048^2, worst 100 * 7.168^2.
  auto at_zero = evaluate_one(*task, std::vector<Gene>(100, 0.0f));
  EXPECT_NEAR(at_zero.fitness[0], 100.0 * (1.0 - (2.048 * 2.048) / (7.168 * 7.168)), 1e-9);
}

TEST(LinearProjection, RastriginIsHundredAtTheOptimumAndZeroAtTheCorner) {
  auto task = make_benchmark_task("rastrigin", {.dimension = 10});
  EXPECT_NEAR(evaluate_one(*task, std::vector<Gene>(10, 2.048f)).fitness[0], 100.0, 1e-4);
  EXPECT_NEAR(evaluate_one(*task, std::vector<Gene>(10, -5.12f)).fitness[0], 0.0, 1e-4);
  // Hand value of the normaliser per gene: 7.168^2 - 10 cos(2 pi 7.168) + 10.
  const double per_gene = 7.168 * 7.168 - 10 * std::cos(2 * std::numbers::pi * 7.168) + 10;
  EXPECT_NEAR(rastrigin_worst_cost(10), 10 * per_gene, 1e-9);
  // x = 2.048 + 0.5 on every gene: y^2 - 10 cos(pi) + 10 = 20.25 per gene.
  const double cost = rastrigin_cost(std::vector<Gene>(10, 2.548f).data(), 10);
  EXPECT_NEAR(cost, 10 * 20.25, 1e-3);
}

TEST(LinearProjection, DescriptorFoldsGenesOutsideTheDomain) {
  // Folded: 1, 5.12 / 10 = 0.512 | -3, 5.12 / -20 = -0.256.
  const std::vector<Gene> x = {1.0f, 10.0f, -3.0f, -20.0f};
  double d[2];
  linear_projection(x.data(), 4, d);
  EXPECT_NEAR(d[0], 1.512, 1e-7);
  EXPECT_NEAR(d[1], -3.256, 1e-7);
  EXPECT_DOUBLE_EQ(fold_gene(5.12), 5.12);
  EXPECT_DOUBLE_EQ(fold_gene(-5.12), -5.12);
  EXPECT_NEAR(fold_gene(5.13), 5.12 / 5.13, 1e-15);
}

TEST(LinearProjection, FusedSphereAgreesWithTheReferenceFunctions) {
  Rng rng(4);
  for (std::size_t n : {2u, 7u, 16u, 100u, 333u}) {
    std::vector<Gene> x(n);
    for (auto& g : x) g = static_cast<Gene>(rng.uniform(-12.0, 12.0));  // some folded
    double fused[2], reference[2];
    const double f = sphere_objective_and_projection(x.data(), n, fused);
    linear_projection(x.data(), n, reference);
    EXPECT_NEAR(f, normalised_objective(sphere_cost(x.data(), n), sphere_worst_cost(n)), 1e-10);
    EXPECT_NEAR(fused[0], reference[0], 1e-10);
    EXPECT_NEAR(fused[1], reference[1], 1e-10);
  }
}

TEST(LinearProjection, DefaultArchiveBoundsAreHalfDimensionTimes512) {
  auto task = make_benchmark_task("sphere");
  const auto& spec = task->spec();
  ASSERT_EQ(spec.descriptor_dim, 2u);
  EXPECT_DOUBLE_EQ(spec.descriptor_low[0], -256.0);
  EXPECT_DOUBLE_EQ(spec.descriptor_high[1], 256.0);
  EXPECT_DOUBLE_EQ(spec.qd_offset, 0.0);
}

TEST(Arm, StraightArmHasZeroVarianceAndReachesFullLength) {
  auto task = make_benchmark_task("arm");
  const auto& spec = task->spec();
  EXPECT_EQ(spec.layout.total(), 12u);
  EXPECT_DOUBLE_EQ(spec.descriptor_high[0], 12.0);
  EXPECT_DOUBLE_EQ(spec.descriptor_low[1], -12.0);
  EXPECT_DOUBLE_EQ(spec.qd_offset, std::numbers::pi * std::numbers::pi);
  auto e = evaluate_one(*task, std::vector<Gene>(12, 0.0f));
  EXPECT_DOUBLE_EQ(e.fitness[0], 0.0);
  EXPECT_NEAR(e.descriptor(0)[0], 12.0, 1e-12);
  EXPECT_NEAR(e.descriptor(0)[1], 0.0, 1e-12);
}

TEST(Arm, HandComputedTwoJointArm) {
  auto task = make_benchmark_task("arm", {.dimension = 2, .link_length = 2.0});
  // Angles pi/2 then -pi/2: links point up then right: end at (2, 2).
  const float half_pi = static_cast<float>(std::numbers::pi / 2);
  auto e = evaluate_one(*task, {half_pi, -half_pi});
  EXPECT_NEAR(e.descriptor(0)[0], 2.0, 1e-6);
  EXPECT_NEAR(e.descriptor(0)[1], 2.0, 1e-6);
  // Variance of {a, -a} is a^2.
  EXPECT_NEAR(e.fitness[0], -double(half_pi) * half_pi, 1e-12);
}

TEST(Arm, AnglesOutsidePlusMinusPiAreClamped) {
  const std::vector<Gene> wild = {10.0f, -10.0f};
  const std::vector<Gene> clamped = {static_cast<Gene>(std::numbers::pi),
                                     static_cast<Gene>(-std::numbers::pi)};
  EXPECT_NEAR(arm_fitness(wild.data(), 2), -std::numbers::pi * std::numbers::pi, 1e-12);
  double a[2], b[2];
  arm_end_effector(wild.data(), 2, 1.0, a);
  arm_end_effector(clamped.data(), 2, 1.0, b);
  EXPECT_NEAR(a[0], b[0], 1e-6);
  EXPECT_NEAR(a[1], b[1], 1e-6);
}

TEST(BenchmarkTasks, InitialTeamsFollowPyribsConventions) {
  auto sphere = make_benchmark_task("sphere");
  TeamBatch batch(sphere->spec().layout, 50);
  sphere->initialise(&batch, 3);
  double sum = 0, sum2 = 0;
  for (Gene g : batch.data()) {
    sum += g;
    sum2 += double(g) * g;
  }
  const double n = batch.data().size();
  EXPECT_NEAR(sum / n, 0.0, 5 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
  TeamBatch again(sphere->spec().layout, 50);
  sphere->initialise(&again, 3);
  EXPECT_EQ(batch.data(), again.data());

  auto arm = make_benchmark_task("arm");
  TeamBatch arms(arm->spec().layout, 500);
  arm->initialise(&arms, 1);
  double lo = 10, hi = -10;
  for (Gene g : arms.data()) lo = std::min<double>(lo, g), hi = std::max<double>(hi, g);
  EXPECT_GE(lo, -std::numbers::pi);
  EXPECT_LE(hi, std::numbers::pi);
  EXPECT_LT(lo, -3.0);
  EXPECT_GT(hi, 3.0);
}

TEST(BenchmarkTasks, GenesSplitIntoAgents) {
  auto task = make_benchmark_task("sphere", {.dimension = 10, .num_agents = 3});
  EXPECT_EQ(task->spec().layout.agent_sizes(), (std::vector<std::size_t>{4, 3, 3}));
}

TEST(BenchmarkTasks, NamesAndErrors) {
  EXPECT_EQ(benchmark_task_names(), (std::vector<std::string>{"sphere", "rastrigin", "arm"}));
  EXPECT_THAT(error_of([&] { make_benchmark_task("sphree"); }),
              AllOf(HasSubstr("sphree"), HasSubstr("sphere, rastrigin, arm")));
  EXPECT_THROW(make_benchmark_task("sphere", {.dimension = 1}), InputError);
  EXPECT_THAT(error_of([&] { make_benchmark_task("arm", {.dimension = 4, .num_agents = 5}); }),
              HasSubstr("num_agents"));
  EXPECT_THAT(error_of([&] { make_benchmark_task("arm", {.link_length = -1}); }),
              HasSubstr("link_length"));
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

// The documented summation of the fused sphere, in plain scalar code: lane k of a half takes
// its genes k, k + 8, ..., lanes are summed in order, folded outside genes added after.
double lane_reference_half(const Gene* x, std::size_t n, double* cost) {
  double c[8] = {}, fold[8] = {}, outside[8] = {};
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = x[i];
    c[i % 8] += (v - kOptimumShift) * (v - kOptimumShift);
    if (std::fabs(v) <= kProjectionBound) {
      fold[i % 8] += v;
    } else {
      any = true;
      outside[i % 8] += kProjectionBound / v;
    }
  }
  double d = 0.0, o = 0.0;
  *cost = 0.0;
  for (int k = 0; k < 8; ++k) {
    d += fold[k];
    o += outside[k];
    *cost += c[k];
  }
  return any ? d + o : d;
}

TEST(LinearProjection, FusedSphereIsTheLaneSumBitForBit) {
  Rng rng(8);
  for (std::size_t n : {2u, 7u, 16u, 17u, 50u, 100u, 101u, 333u}) {
    std::vector<Gene> x(n);
    for (auto& g : x) g = static_cast<Gene>(rng.uniform(n == 100 ? -5.0 : -12.0, 5.0));
    double fused[2], expected[2], cost_first, cost_second;
    const double f = sphere_objective_and_projection(x.data(), n, fused);
    expected[0] = lane_reference_half(x.data(), n / 2, &cost_first);
    expected[1] = lane_reference_half(x.data() + n / 2, n - n / 2, &cost_second);
    EXPECT_EQ(fused[0], expected[0]) << n;
    EXPECT_EQ(fused[1], expected[1]) << n;
    EXPECT_EQ(f, normalised_objective(cost_first + cost_second, sphere_worst_cost(n))) << n;
  }
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

// The batch entry of the evaluator: every team as the documented lane sum, bit for bit, and
// as the one-team entry; halves with and without genes outside the domain, full and partial
// vectors.
TEST(LinearProjection, FusedSphereBatchIsTheLaneSumBitForBit) {
  Rng rng(9);
  for (std::size_t n : {2u, 7u, 9u, 16u, 17u, 31u, 50u, 100u, 101u, 333u}) {
    const std::size_t count = 6;
    std::vector<Gene> x(count * n);
    for (std::size_t b = 0; b < count; ++b) {
      const double low = b % 3 == 0 ? -5.0 : (b % 3 == 1 ? -12.0 : -5.2);
      for (std::size_t i = 0; i < n; ++i) {
        x[b * n + i] = static_cast<Gene>(rng.uniform(low, b % 2 ? 9.0 : 5.0));
      }
    }
    std::vector<double> fitness(count), descriptors(2 * count);
    sphere_objective_and_projection_many(x.data(), n, count, fitness.data(), descriptors.data());
    for (std::size_t b = 0; b < count; ++b) {
      const Gene* team = x.data() + b * n;
      double expected[2], cost_first, cost_second, one[2];
      expected[0] = lane_reference_half(team, n / 2, &cost_first);
      expected[1] = lane_reference_half(team + n / 2, n - n / 2, &cost_second);
      const double f = normalised_objective(cost_first + cost_second, sphere_worst_cost(n));
      EXPECT_EQ(descriptors[2 * b], expected[0]) << n << " " << b;
      EXPECT_EQ(descriptors[2 * b + 1], expected[1]) << n << " " << b;
      EXPECT_EQ(fitness[b], f) << n << " " << b;
      EXPECT_EQ(sphere_objective_and_projection(team, n, one), f) << n << " " << b;
      EXPECT_EQ(one[0], expected[0]);
      EXPECT_EQ(one[1], expected[1]);
    }
  }
}

}  // namespace
}  // namespace mixme
