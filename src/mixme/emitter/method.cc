#include "mixme/emitter/method.h"

#include <stdexcept>

#include "mixme/core/error.h"

namespace mixme {
namespace {

struct MethodDef {
  Method method;
  const char* name;
  bool single_agent;
  Proportions mix;  // shares in operator-table order; unlisted operators 0
};

// One line per method; the order is that of method_names() (and of studies' defaults).
constexpr MethodDef kMethods[] = {
    {Method::kSingle, "single", true, {{0.5, 0.5, 0.0}}},
    {Method::kNaive, "naive", false, {{0.5, 0.5, 0.0}}},
    {Method::kMixMe, "mixme", false, {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}}},
    // PGA-ME (shares: mutation, isoline, crossover, gaussian, sbx, pg).
    {Method::kPgaSingle, "pga-single", true, {{0.0, 0.5, 0.0, 0.0, 0.0, 0.5}}},
    {Method::kPgaNaive, "pga-naive", false, {{0.25, 0.25, 0.0, 0.0, 0.0, 0.5}}},
    {Method::kPgaMixMe, "pga-mixme", false, {{1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0, 0.0, 0.0, 0.5}}},
};

const MethodDef& def(Method method) {
  for (const MethodDef& m : kMethods) {
    if (m.method == method) return m;
  }
  throw std::logic_error("method missing from kMethods");
}

}  // namespace

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodDef& m : kMethods) names.push_back(m.name);
  return names;
}

std::vector<std::string> paper_method_names() {
  const Operator pg = parse_operator(kPolicyGradientOperator.name);
  std::vector<std::string> names;
  for (const MethodDef& m : kMethods) {
    if (m.mix.share[pg] == 0.0) names.push_back(m.name);
  }
  return names;
}

Method parse_method(const std::string& name) {
  for (const MethodDef& m : kMethods) {
    if (name == m.name) return m.method;
  }
  fail_unknown("method", name, method_names());
}

std::string method_name(Method method) { return def(method).name; }

bool single_agent(Method method) { return def(method).single_agent; }

Proportions default_proportions(Method method) { return def(method).mix; }

}  // namespace mixme
