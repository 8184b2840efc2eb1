#pragma once
// Shared pieces of the pybind11 extension mixme._mixme: argument checks that raise the
// Python exception a user expects (TypeError for a wrong dtype, ValueError for a wrong shape
// or value), conversions of engine results to numpy, and the per-concept binders.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"
#include "mixme/core/evaluator.h"
#include "mixme/core/team.h"
#include "mixme/experiment/checkpoint.h"

namespace mixme::python {

namespace py = pybind11;

using GeneArray = py::array_t<float, py::array::c_style>;
using DoubleArray = py::array_t<double, py::array::c_style>;

// `what` as a C-contiguous float32 array of shape [rows, columns] (rows < 0: any), or of shape
// [columns] when one_d. Raises TypeError for another dtype, ValueError for another shape;
// context names what the columns are ("a team of hopper/3x1 has 8963 genes").
GeneArray require_genes(const py::handle& obj, const std::string& what, std::size_t columns,
                        const std::string& context, bool one_d = false);
// A numeric array converted to float64 with the given shape (-1: any extent); TypeError for a
// non-numeric dtype, ValueError for another shape.
DoubleArray require_doubles(const py::handle& obj, const std::string& what,
                            const std::vector<py::ssize_t>& shape);

// Copies genes [n, layout.total()] into a new batch (no GIL needed).
TeamBatch batch_from_genes(const GeneArray& genes, const TeamLayout& layout);
// fitness, descriptors, lengths, terms, term_names, env_steps as numpy arrays (one copy).
py::dict evaluations_to_dict(const Evaluations& evals);
// One metrics.csv row (docs/FORMATS.md) without wall_time, as a dict.
py::dict metrics_to_dict(const IterationMetrics& m);
// An archive's cells (fitness, descriptors, centroids, filled, genes [cells x team genes]).
py::dict archive_to_dict(const Checkpoint& ckpt);

void bind_env(py::module_& m);
void bind_evaluator(py::module_& m);
void bind_map_elites(py::module_& m);
void bind_runs(py::module_& m);

}  // namespace mixme::python
