#pragma once
// A study plan (studies/*.yaml, docs/STUDY.md): robots x methods x seeds [x variants], each
// unit one training run, layered on a base config the way --config and --set are, plus the
// generalisation protocol applied to every final archive.
//
// Config layers of a unit, lowest first: defaults < base file < plan `set` < plan
// `budget.<robot>` < the variant's overrides < env, method and seed of the unit.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mixme/experiment/config.h"

namespace mixme {

// A plan's seeds: a count or a list of at most this many.
inline constexpr std::uint64_t kMaxPlanSeeds = 10000;

struct StudyVariant {
  std::string name;         // part of the unit id: <robot>/<method>-<name>/seed<k>
  std::string base;         // optional base config pattern of this variant ("" = the plan's)
  std::string config_yaml;  // overrides (a YAML mapping of config keys)
};

struct StudyGeneralisation {
  std::vector<std::string> perturbations;                  // gravity, leg
  std::map<std::string, std::vector<double>> multipliers;  // per perturbation (default: paper's)
  int episodes = 9;                                        // per elite and multiplier
  std::size_t elites = 16;  // the elites of highest archived fitness; 0 = every elite
  // selection: top (the `elites` of highest archived fitness) | spread (`elites` spread over
  // the descriptor space, the best first: spread_stored_elites).
  bool spread = false;
};

// Corrected metrics of every unit's final archive (corrected_metrics.h): K re-evaluations per
// elite, per robot or one for all.
struct StudyCorrection {
  int episodes = 8;
  // The re-evaluation's cap: this share of the unit's training steps (corrected_metrics).
  double max_step_share = 0.45;
  std::map<std::string, int> robot_episodes;  // overrides per robot
  int episodes_for(const std::string& robot) const {
    const auto it = robot_episodes.find(robot);
    return it == robot_episodes.end() ? episodes : it->second;
  }
};

struct StudyPlan {
  std::string path;  // the plan file
  std::string name;  // results/<name>, runs/<name>
  std::string description;
  std::vector<std::string> robots;
  std::vector<std::string> methods;
  std::vector<std::uint64_t> seeds;
  std::vector<StudyVariant> variants;  // empty: one unnamed variant
  std::string base;                    // base config pattern ({robot}, {method}, {variant})
  std::string set_yaml;                // overrides for every unit
  std::map<std::string, std::string> budget_yaml;  // per robot overrides
  bool has_generalisation = false;
  StudyGeneralisation generalisation;
  bool has_correction = false;
  StudyCorrection correction;
  // false: once a unit is recorded, its run folder's checkpoint.h5 (the final archive) is
  // deleted; the results folder keeps everything the reports read. For units whose archives
  // do not fit on disk together (simple_spread at N = 48: 4.3 GB each).
  bool keep_checkpoints = true;
};

struct StudyUnit {
  std::string robot, method, variant;
  std::uint64_t seed = 0;
  ExperimentConfig config;  // validated
  // "<robot>/<method>[-<variant>]/seed<k>": the unit's folder under results/ and runs/.
  std::string id() const;
};

// Reads and checks a plan. Throws InputError naming the plan, the key and the valid choices.
StudyPlan read_study_plan(const std::string& path);
// Every unit of the plan, seed-major (every robot and method of seed 1 first), configs
// built and validated. Throws InputError naming the unit for a bad config.
std::vector<StudyUnit> study_units(const StudyPlan& plan);
// Units whose id matches pattern ('*' matches any run of characters, e.g. "ant/*/seed1");
// "" matches every unit. Throws InputError if nothing matches.
std::vector<StudyUnit> filter_units(const std::vector<StudyUnit>& units,
                                    const std::string& pattern);
// Glob match with '*' only.
bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace mixme
