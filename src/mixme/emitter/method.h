#pragma once
// The methods: presets of one MAP-Elites loop. A method fixes the team layout (single: one
// policy over the whole robot; otherwise one per agent) and the default operator
// proportions. The three of the paper are the table in method.cc; add a method there.

#include <string>
#include <vector>

#include "mixme/emitter/emitter.h"

namespace mixme {

enum class Method { kSingle, kNaive, kMixMe, kPgaSingle, kPgaNaive, kPgaMixMe };

// "single", "naive", "mixme", "pga-single", "pga-naive", "pga-mixme"; parse throws
// InputError listing the valid names.
Method parse_method(const std::string& name);
std::string method_name(Method method);
std::vector<std::string> method_names();
// The paper's three (single, naive, mixme: every method without policy gradients), the
// methods a study plan without `methods:` runs.
std::vector<std::string> paper_method_names();

// True for methods whose team is one agent over the whole robot (or benchmark genotype).
bool single_agent(Method method);

// Default proportions: single and naive 1/2 mutation + 1/2 isoline; mixme 1/3 each of
// mutation, isoline and crossover. The PGA-ME methods give half the batch to policy
// gradients (pg, one slot of it the greedy actor team) and the other half to a GA:
// pga-single QDax's PGA-ME (isoline, one agent over the whole robot), pga-naive naive's
// operators (1/4 mutation + 1/4 isoline), pga-mixme Mix-ME's (1/6 each of mutation,
// isoline and crossover). Every other operator of the table gets 0.
Proportions default_proportions(Method method);

}  // namespace mixme
