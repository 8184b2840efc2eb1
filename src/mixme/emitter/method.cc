#include "mixme/emitter/method.h"

#include "mixme/core/error.h"

namespace mixme {

std::vector<std::string> method_names() { return {"single", "naive", "mixme"}; }

Method parse_method(const std::string& name) {
  if (name == "single") return Method::kSingle;
  if (name == "naive") return Method::kNaive;
  if (name == "mixme") return Method::kMixMe;
  fail_unknown("method", name, method_names());
}

std::string method_name(Method method) {
  switch (method) {
    case Method::kSingle:
      return "single";
    case Method::kNaive:
      return "naive";
    case Method::kMixMe:
      return "mixme";
  }
  return "unknown";
}

Proportions default_proportions(Method method) {
  switch (method) {
    case Method::kSingle:
    case Method::kNaive:
      return {0.5, 0.5, 0.0};
    case Method::kMixMe:
      return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  }
  return {};
}

}  // namespace mixme
