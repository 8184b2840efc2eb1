#include "mixme/variation/operator_table.h"

#include <cmath>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"

namespace mixme {
namespace {

std::string bound_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return shortest_text(v);
}

}  // namespace

namespace detail {
const OperatorDef* registered_operators[kMaxRegisteredOperators] = {};
std::size_t num_registered_operators = 0;
}  // namespace detail

std::string range_text(const OperatorParam& param) {
  return std::string(param.low_open || std::isinf(param.low) ? "(" : "[") + bound_text(param.low) +
         ", " + bound_text(param.high) + (param.high_open || std::isinf(param.high) ? ")" : "]");
}

std::string param_error(const OperatorParam& param, double value) {
  const bool above = param.low_open ? value > param.low : value >= param.low;
  const bool below = param.high_open ? value < param.high : value <= param.high;
  if (std::isfinite(value) && above && below) return "";
  return std::string(param.key) + " = " + bound_text(value) +
         " is invalid (valid range: " + range_text(param) + ")";
}

const char* operator_name(Operator op) {
  return op < num_operators() ? operator_def(op).name : "unknown";
}

std::vector<std::string> operator_names() {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < num_operators(); ++k) names.push_back(operator_def(k).name);
  return names;
}

Operator parse_operator(const std::string& name) {
  for (std::size_t k = 0; k < num_operators(); ++k) {
    if (name == operator_def(k).name) return static_cast<Operator>(k);
  }
  fail_unknown("operator", name, operator_names());
}

std::vector<const OperatorParam*> operator_params() {
  std::vector<const OperatorParam*> params;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    for (const OperatorParam& p : operator_def(k).params) params.push_back(&p);
  }
  return params;
}

void validate(const VariationParams& params) {
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const OperatorDef& def = operator_def(k);
    for (const OperatorParam& p : def.params) {
      const std::string error = param_error(p, params.*p.field);
      if (!error.empty()) throw InputError(error);
    }
    if (def.check) def.check(params);
  }
}

void register_operator(const OperatorDef& def) {
  for (std::size_t k = 0; k < num_operators(); ++k) {
    if (std::string(operator_def(k).name) == def.name) {
      throw std::logic_error(std::string("operator '") + def.name + "' is registered twice");
    }
  }
  if (detail::num_registered_operators == kMaxRegisteredOperators) {
    throw std::logic_error(std::string("operator '") + def.name + "': more than " +
                           std::to_string(kMaxRegisteredOperators) +
                           " registered operators (kMaxRegisteredOperators)");
  }
  detail::registered_operators[detail::num_registered_operators++] = &def;
}

}  // namespace mixme
