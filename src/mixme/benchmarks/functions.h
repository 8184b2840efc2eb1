#pragma once
// The benchmark functions, defined as pyribs defines them (examples/sphere.py,
// examples/arm_repertoire, Fontaine et al. 2020 "linear projection"), so that results compare
// one to one. All functions read n genes and accumulate in double.

#include <cstddef>

#include "mixme/core/types.h"

namespace mixme {

// Linear projection domain and optimum: genes are nominally in [-5.12, 5.12]; the optimum is
// x_i = 2.048 (= 0.4 * 5.12).
inline constexpr double kProjectionBound = 5.12;
inline constexpr double kOptimumShift = 2.048;

// sum (x_i - 2.048)^2.
double sphere_cost(const Gene* x, std::size_t n);
// 10 n + sum (y_i^2 - 10 cos(2 pi y_i)), y = x - 2.048.
double rastrigin_cost(const Gene* x, std::size_t n);
// Costs at the corner x = -5.12 (the normalisers): n (5.12 + 2.048)^2, rastrigin likewise.
double sphere_worst_cost(std::size_t n);
double rastrigin_worst_cost(std::size_t n);
// 100 (worst - cost) / worst: 100 at the optimum, 0 at the corner.
inline double normalised_objective(double cost, double worst) {
  return 100.0 * (worst - cost) / worst;
}
// Gene folding of the projection: x if |x| <= 5.12, else 5.12 / x.
inline double fold_gene(double x) {
  return (x >= -kProjectionBound && x <= kProjectionBound) ? x : kProjectionBound / x;
}
// descriptor[0] = sum of folded genes [0, n/2), descriptor[1] = sum of folded [n/2, n).
void linear_projection(const Gene* x, std::size_t n, double* descriptor);
// The descriptor box of the projection: +-5.12 * n / 2 (upper half when n is odd).
double linear_projection_bound(std::size_t n);

// Sphere objective and descriptor in one pass over the genes (the hot loop of the sphere
// benchmark). Sums in eight interleaved lanes, so values agree with the functions above to
// rounding (~1e-12 relative), not bit for bit; results are the same bits on every CPU.
double sphere_objective_and_projection(const Gene* x, std::size_t n, double* descriptor);
// sphere_objective_and_projection for `count` teams of n genes stored one after another:
// fitness[b] = sphere_objective_and_projection(x + b n, n, descriptors + 2 b), the same bits,
// in one call (the benchmark evaluator's batch).
void sphere_objective_and_projection_many(const Gene* x, std::size_t n, std::size_t count,
                                          double* fitness, double* descriptors);

// Planar arm (Cully et al. 2015, Vassiliades et al. 2018, pyribs' arm_repertoire): gene j is
// the angle of joint j relative to the previous link, clamped to [-pi, pi] before use (pyribs
// clips its solutions to these bounds). Fitness = -variance of the clamped angles (population
// variance, as numpy.var); the descriptor is the end effector (x, y) =
// sum_j link (cos, sin)(angle_0 + ... + angle_j).
double arm_fitness(const Gene* angles, std::size_t n);
void arm_end_effector(const Gene* angles, std::size_t n, double link_length, double* xy);

}  // namespace mixme
