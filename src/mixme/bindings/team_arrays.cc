#include "mixme/bindings/team_arrays.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace mixme::python {

GeneArray require_teams(const py::handle& genes, const TaskSpec& spec) {
  const std::size_t total = spec.layout.total();
  return require_genes(genes, "genes", total,
                       "a team of " + spec.name + " has " + std::to_string(total) + " genes");
}

GeneArray teams_to_numpy(const TeamBatch& batch) {
  GeneArray out(
      {static_cast<py::ssize_t>(batch.size()), static_cast<py::ssize_t>(batch.layout().total())});
  std::copy(batch.data().begin(), batch.data().end(), out.mutable_data());
  return out;
}

Evaluations evaluations_from_numpy(const py::handle& fitness, const py::handle& descriptors,
                                   const py::handle& lengths,
                                   std::optional<std::uint64_t> env_steps, std::size_t n,
                                   std::size_t descriptor_dim) {
  const auto rows = static_cast<py::ssize_t>(n);
  const auto dim = static_cast<py::ssize_t>(descriptor_dim);
  const DoubleArray f = require_doubles(fitness, "fitness", {rows});
  const DoubleArray d = require_doubles(descriptors, "descriptors", {rows, dim});
  Evaluations evals;
  evals.resize(n, descriptor_dim);
  std::copy(f.data(), f.data() + rows, evals.fitness.begin());
  std::copy(d.data(), d.data() + rows * dim, evals.descriptors.begin());
  std::uint64_t steps = 0;
  if (!lengths.is_none()) {
    const DoubleArray l = require_doubles(lengths, "lengths", {rows});
    constexpr double kMaxLength = std::numeric_limits<std::int32_t>::max();
    for (py::ssize_t b = 0; b < rows; ++b) {
      const double v = l.data()[b];
      if (!std::isfinite(v) || v < 0 || v > kMaxLength || v != std::floor(v)) {
        throw py::value_error("lengths[" + std::to_string(b) +
                              "] must be a whole number of control steps in [0, 2**31 - 1], got " +
                              py::repr(py::float_(v)).cast<std::string>());
      }
      evals.length[b] = static_cast<std::int32_t>(v);
      steps += static_cast<std::uint64_t>(evals.length[b]);
    }
  }
  evals.env_steps = env_steps.value_or(steps);
  return evals;
}

}  // namespace mixme::python
