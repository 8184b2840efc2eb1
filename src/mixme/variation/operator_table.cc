#include "mixme/variation/operator_table.h"

#include <cmath>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"

namespace mixme {
namespace {

std::string bound_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return shortest_text(v);
}

}  // namespace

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
  return op < kNumOperators ? operator_def(op).name : "unknown";
}

std::vector<std::string> operator_names() {
  std::vector<std::string> names;
  for (const OperatorDef* def : kOperatorTable) names.push_back(def->name);
  return names;
}

Operator parse_operator(const std::string& name) {
  for (std::size_t k = 0; k < kNumOperators; ++k) {
    if (name == kOperatorTable[k]->name) return static_cast<Operator>(k);
  }
  fail_unknown("operator", name, operator_names());
}

std::vector<const OperatorParam*> operator_params() {
  std::vector<const OperatorParam*> params;
  for (const OperatorDef* def : kOperatorTable) {
    for (const OperatorParam& p : def->params) params.push_back(&p);
  }
  return params;
}

void validate(const VariationParams& params) {
  for (const OperatorDef* def : kOperatorTable) {
    for (const OperatorParam& p : def->params) {
      const std::string error = param_error(p, params.*p.field);
      if (!error.empty()) throw InputError(error);
    }
    if (def->check) def->check(params);
  }
}

}  // namespace mixme
