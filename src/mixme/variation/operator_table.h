#pragma once
// The variation operators, one entry each. The batch split and operator ids (Emitter), the
// mix.<name> and parameter config keys, the metrics.csv columns and the Python readers all
// derive from this table. To add an operator: write its function file with its entry and
// add one line below (docs/EXTENDING.md); outside the library, register_operator. Order is
// part of the reproducibility contract: batch slots are laid out in table order (the
// built-in entries, then the registered ones), so only append.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "mixme/variation/gaussian_mutation.h"
#include "mixme/variation/isoline.h"
#include "mixme/variation/operator.h"
#include "mixme/variation/policy_gradient.h"
#include "mixme/variation/polynomial_mutation.h"
#include "mixme/variation/sbx.h"
#include "mixme/variation/team_crossover.h"

namespace mixme {

inline constexpr const OperatorDef* kOperatorTable[] = {
    &kPolynomialMutationOperator,  // "mutation"
    &kIsolineOperator,             // "isoline"
    &kTeamCrossoverOperator,       // "crossover"
    &kGaussianMutationOperator,    // "gaussian"
    &kSbxOperator,                 // "sbx"
    &kPolicyGradientOperator,      // "pg"
};
// The built-in operators.
inline constexpr std::size_t kNumOperators = std::size(kOperatorTable);
// Room for operators registered from outside the library (register_operator), and the
// size of every per-operator array (shares, counts, metrics): index = Operator.
inline constexpr std::size_t kMaxRegisteredOperators = 4;
inline constexpr std::size_t kMaxOperators = kNumOperators + kMaxRegisteredOperators;

namespace detail {
// The registered operators, [0, num_registered_operators); constant-initialised, so a
// registration during static initialisation is safe.
extern const OperatorDef* registered_operators[kMaxRegisteredOperators];
extern std::size_t num_registered_operators;
}  // namespace detail

// An operator's index in the table (what a batch slot records).
using Operator = std::uint8_t;
// The built-in operators and the registered ones: ids [0, num_operators()).
inline std::size_t num_operators() { return kNumOperators + detail::num_registered_operators; }
inline const OperatorDef& operator_def(std::size_t op) {
  return op < kNumOperators ? *kOperatorTable[op]
                            : *detail::registered_operators[op - kNumOperators];
}
const char* operator_name(Operator op);
// Every operator name in table order.
std::vector<std::string> operator_names();
// The index of name; throws InputError listing the valid names.
Operator parse_operator(const std::string& name);

// Every operator parameter in table order (operator by operator).
std::vector<const OperatorParam*> operator_params();

// Appends an operator defined outside the library (a program's own, or tests/extending/)
// after the built-in ones. Call before any config is read, typically from an
// OperatorRegistration at namespace scope; not thread-safe. Its parameters must be fields
// of VariationParams (an operator outside the library usually has none). Throws
// std::logic_error if the name is taken or more than kMaxRegisteredOperators are registered.
void register_operator(const OperatorDef& def);
struct OperatorRegistration {
  explicit OperatorRegistration(const OperatorDef& def) { register_operator(def); }
};

}  // namespace mixme
