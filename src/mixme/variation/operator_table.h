#pragma once
// The variation operators, one entry each. The batch split and operator ids (Emitter), the
// mix.<name> and parameter config keys, the metrics.csv columns and the Python readers all
// derive from this table. To add an operator: write its function file with its entry and
// add one line below (docs/EXTENDING.md). Order is part of the reproducibility contract:
// batch slots are laid out in table order, so only append.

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
inline constexpr std::size_t kNumOperators = std::size(kOperatorTable);

// An operator's index in the table (what a batch slot records).
using Operator = std::uint8_t;
inline const OperatorDef& operator_def(Operator op) { return *kOperatorTable[op]; }
const char* operator_name(Operator op);
// Every operator name in table order.
std::vector<std::string> operator_names();
// The index of name; throws InputError listing the valid names.
Operator parse_operator(const std::string& name);

// Every operator parameter in table order (operator by operator).
std::vector<const OperatorParam*> operator_params();

}  // namespace mixme
