#pragma once
// What the operator table (operator_table.h) records about one variation operator: its
// name, the parents it needs, its random stream, the function that makes offspring and its
// parameters. Everything that names an operator derives from these entries.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "mixme/core/rng.h"
#include "mixme/core/team.h"
#include "mixme/core/types.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

// One numeric parameter: the config key that sets it, the VariationParams field that holds
// it (its default is that field's default) and its valid range.
struct OperatorParam {
  const char* key;   // config key, e.g. "gaussian.sigma"
  const char* help;  // one line for `mixme train --help` and docs
  double VariationParams::*field;
  double low;             // valid range: low <= value <= high, or < where open
  double high;            // +-infinity for no bound
  bool low_open = false;  // true: value > low
  bool high_open = false;
};

// "[0, 1]", "(0, inf)", ... for messages.
std::string range_text(const OperatorParam& param);
// "" if value is finite and inside the range, else "<key> = <value> is invalid (valid
// range: <range>)".
std::string param_error(const OperatorParam& param, double value);

// One call of an operator's make function: count offspring (1 <= count <= max_group) of
// consecutive batch slots. Child k is built from parents[k * num_parents + p], p <
// num_parents (whole teams of layout.total() genes, drawn uniformly from the archive by the
// emitter), with rngs[k] = Rng::stream(seed, purpose, iteration, slot of child k). Children
// never alias parents.
// The gradient operator also gets the run's learner (nullptr for every other operator, and
// when the run has none), the seed and the iteration.
class GradientLearner;
struct OperatorCall {
  std::size_t count;
  std::size_t num_parents;
  const Gene* const* parents;
  Gene* const* children;
  const TeamLayout* layout;
  const VariationParams* params;
  Rng* rngs;
  GradientLearner* learner = nullptr;
  std::uint64_t seed = 0;
  std::uint64_t iteration = 0;
};

// An entry is written with designated initialisers naming only what differs from the
// defaults: one parent per offspring, any team size, one offspring per make() call, no
// parameters, no check, metrics columns only at a share > 0, no learner.
struct OperatorDef {
  // Names the mix.<name> share key, the emitted_<name>/added_<name> metrics columns and
  // the operator in messages.
  const char* name;
  const char* help;  // help of the mix.<name> key
  // Parents per offspring; 0 = one per agent of the team.
  std::size_t parents = 1;
  // Smallest team the operator works on (crossover: 2); mix.<name> > 0 with fewer agents is
  // an InputError.
  std::size_t min_agents = 1;
  // Stream of the operator's draws: Rng::stream(seed, purpose, iteration, slot).
  Purpose purpose;
  // Most offspring one make() call takes; > 1 lets an operator step several random streams
  // in lockstep (isoline). Consecutive slots of the operator are grouped up to this size.
  std::size_t max_group = 1;
  void (*make)(const OperatorCall& call) = nullptr;
  std::span<const OperatorParam> params = {};  // none by default
  // Checks between parameters beyond their ranges (nullptr: none); throws InputError
  // naming the key.
  void (*check)(const VariationParams& params) = nullptr;
  // The paper's three operators have metrics.csv columns even at share 0 (the format of
  // existing run folders); others only when their share is > 0.
  bool always_in_metrics = false;
  // True for an operator that works through the run's GradientLearner (OperatorCall::learner;
  // policy gradient): its children depend on the learned state and share its minibatches, so
  // the per-slot contract above holds for its random streams only (pga/pga_learner.h).
  bool needs_learner = false;
};

}  // namespace mixme
