#pragma once
// The methods: presets of one MAP-Elites loop. A method fixes the team layout (single: one
// policy over the whole robot; otherwise one per agent) and the default operator
// proportions. The three of the paper are the table in method.cc; add a method there.

#include <string>
#include <vector>

#include "mixme/emitter/emitter.h"

namespace mixme {

enum class Method { kSingle, kNaive, kMixMe };

// "single", "naive", "mixme"; parse throws InputError listing the valid names.
Method parse_method(const std::string& name);
std::string method_name(Method method);
std::vector<std::string> method_names();

// True for methods whose team is one agent over the whole robot (or benchmark genotype).
bool single_agent(Method method);

// Default proportions: single and naive 1/2 mutation + 1/2 isoline; mixme 1/3 each of
// mutation, isoline and crossover. Every other operator of the table gets 0.
Proportions default_proportions(Method method);

}  // namespace mixme
