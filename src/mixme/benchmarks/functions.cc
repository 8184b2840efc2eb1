#include "mixme/benchmarks/functions.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mixme {
namespace {

// Four interleaved partial sums: a fixed summation order (so results repeat bit for bit)
// that still pipelines.
template <typename F>
double sum_terms(const Gene* x, std::size_t begin, std::size_t end, F term) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    for (std::size_t k = 0; k < 4; ++k) acc[k] += term(static_cast<double>(x[i + k]));
  }
  for (; i < end; ++i) acc[0] += term(static_cast<double>(x[i]));
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

double rastrigin_term(double x) {
  const double y = x - kOptimumShift;
  return y * y - 10.0 * std::cos(2.0 * std::numbers::pi * y) + 10.0;
}

double clamp_angle(Gene a) {
  return std::clamp(static_cast<double>(a), -std::numbers::pi, std::numbers::pi);
}

}  // namespace

double sphere_cost(const Gene* x, std::size_t n) {
  return sum_terms(x, 0, n, [](double v) {
    const double y = v - kOptimumShift;
    return y * y;
  });
}

double rastrigin_cost(const Gene* x, std::size_t n) { return sum_terms(x, 0, n, rastrigin_term); }

double sphere_worst_cost(std::size_t n) {
  const double y = -kProjectionBound - kOptimumShift;
  return static_cast<double>(n) * y * y;
}

double rastrigin_worst_cost(std::size_t n) {
  return static_cast<double>(n) * rastrigin_term(-kProjectionBound);
}

void linear_projection(const Gene* x, std::size_t n, double* descriptor) {
  const std::size_t half = n / 2;
  descriptor[0] = sum_terms(x, 0, half, fold_gene);
  descriptor[1] = sum_terms(x, half, n, fold_gene);
}

double linear_projection_bound(std::size_t n) {
  return kProjectionBound * static_cast<double>(n - n / 2);
}

double sphere_objective_and_projection(const Gene* x, std::size_t n, double* descriptor) {
  linear_projection(x, n, descriptor);
  return normalised_objective(sphere_cost(x, n), sphere_worst_cost(n));
}

double arm_fitness(const Gene* angles, std::size_t n) {
  double mean = 0.0;
  for (std::size_t j = 0; j < n; ++j) mean += clamp_angle(angles[j]);
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double d = clamp_angle(angles[j]) - mean;
    var += d * d;
  }
  return -var / static_cast<double>(n);
}

void arm_end_effector(const Gene* angles, std::size_t n, double link_length, double* xy) {
  double theta = 0.0, x = 0.0, y = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    theta += clamp_angle(angles[j]);
    x += link_length * std::cos(theta);
    y += link_length * std::sin(theta);
  }
  xy[0] = x;
  xy[1] = y;
}

}  // namespace mixme
