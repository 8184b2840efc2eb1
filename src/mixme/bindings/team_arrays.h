#pragma once
// A task's teams and their evaluations as numpy arrays, for the bindings that take or return
// them (MapElitesCore, EvaluatorCore): one argument check, one message.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "mixme/bindings/bindings.h"
#include "mixme/core/evaluator.h"
#include "mixme/core/task.h"
#include "mixme/core/team.h"

namespace mixme::python {

// genes as [n_teams, spec.layout.total()] float32 (require_genes; the ValueError says how
// many genes a team of spec.name has).
GeneArray require_teams(const py::handle& genes, const TaskSpec& spec);
// The batch's genes as a new [size, layout.total()] float32 array.
GeneArray teams_to_numpy(const TeamBatch& batch);
// Evaluations of n teams told from Python: fitness [n], descriptors [n, descriptor_dim],
// lengths [n] or None; env_steps defaults to the sum of the lengths (0 without them).
// TypeError / ValueError (require_doubles) name the argument with the wrong dtype or shape.
Evaluations evaluations_from_numpy(const py::handle& fitness, const py::handle& descriptors,
                                   const py::handle& lengths,
                                   std::optional<std::uint64_t> env_steps, std::size_t n,
                                   std::size_t descriptor_dim);

}  // namespace mixme::python
