#pragma once
// The three methods of the paper. They share one MAP-Elites loop and differ in the team
// layout (single: one policy over the whole robot) and the operator proportions.

#include <string>
#include <vector>

#include "mixme/emitter/emitter.h"

namespace mixme {

enum class Method { kSingle, kNaive, kMixMe };

// "single", "naive", "mixme"; parse throws InputError listing the valid names.
Method parse_method(const std::string& name);
std::string method_name(Method method);
std::vector<std::string> method_names();

// Default proportions: single and naive 1/2 mutation + 1/2 isoline; mixme 1/3 each.
Proportions default_proportions(Method method);

}  // namespace mixme
