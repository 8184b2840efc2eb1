#include "mixme/study/study_plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/emitter/method.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/particles/particle_task.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string>& plan_keys() {
  static const std::vector<std::string> keys = {
      "name", "description", "robots", "methods",        "seeds",      "variants",
      "base", "set",         "budget", "generalisation", "correction", "keep_checkpoints"};
  return keys;
}

const std::vector<std::string>& generalisation_keys() {
  static const std::vector<std::string> keys = {"perturbations", "multipliers", "episodes",
                                                "elites", "selection"};
  return keys;
}

[[noreturn]] void fail_unknown_in(const std::string& where, const std::string& what,
                                  const std::string& name, const std::vector<std::string>& valid) {
  throw InputError(where + ": unknown " + what + " '" + name + "' (valid: " + join_choices(valid) +
                   ")");
}

void check_keys(const YAML::Node& map, const std::vector<std::string>& valid,
                const std::string& where) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      fail_unknown_in(where, "key", key, valid);
    }
    if (!seen.insert(key).second) throw InputError(where + ": key '" + key + "' appears twice");
  }
}

std::vector<std::string> string_list(const YAML::Node& node, const std::string& where) {
  std::vector<std::string> out;
  if (node.IsScalar()) {
    out.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) throw InputError(where + ": expected a list of names");
      out.push_back(item.Scalar());
    }
  } else {
    throw InputError(where + ": expected a list of names");
  }
  if (out.empty()) throw InputError(where + ": the list is empty");
  std::set<std::string> unique(out.begin(), out.end());
  if (unique.size() != out.size()) throw InputError(where + ": a name appears twice");
  return out;
}

std::uint64_t to_uint(const YAML::Node& node, const std::string& where) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  std::uint64_t v = 0;
  std::size_t used = 0;
  try {
    if (text.empty() || text[0] == '-' || text[0] == '+') throw std::invalid_argument(text);
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw InputError(where + ": expected a non-negative integer, got '" + text + "'");
  }
  return v;
}

double to_double(const YAML::Node& node, const std::string& where) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(where + ": expected a number, got '" + text + "'");
}

// A mapping of config keys, as YAML text the config reader applies.
std::string overrides_yaml(const YAML::Node& node, const std::string& where) {
  if (node.IsNull()) return "";
  if (!node.IsMap()) throw InputError(where + ": expected a mapping of config keys");
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = text.find(from); pos != std::string::npos;
       pos = text.find(from, pos + to.size())) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

// A path of the plan, relative to the plan file's folder unless absolute.
std::string plan_relative(const StudyPlan& plan, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(plan.path).parent_path() / path).lexically_normal().string();
}

}  // namespace

std::string StudyUnit::id() const {
  return robot + "/" + method + (variant.empty() ? "" : "-" + variant) + "/seed" +
         std::to_string(seed);
}

bool glob_match(const std::string& pattern, const std::string& text) {
  // Iterative '*' matching with backtracking to the last star.
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

StudyPlan read_study_plan(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError("study plan '" + path + "' is not a readable file");
  }
  const std::string where = "plan '" + path + "'";
  const std::string text = read_text_file(path, where);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(where + ": expected a mapping (name, robots, methods, ...)");
  check_keys(root, plan_keys(), where);

  StudyPlan plan;
  plan.path = path;
  if (!root["name"] || !root["name"].IsScalar() || root["name"].Scalar().empty()) {
    throw InputError(where + ": 'name' is missing (it names results/<name>/)");
  }
  plan.name = root["name"].Scalar();
  for (char c : plan.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      throw InputError(where + ": name '" + plan.name +
                       "' may only hold letters, digits, '-', '_' and '.'");
    }
  }
  if (root["description"]) plan.description = root["description"].as<std::string>();

  if (!root["robots"]) throw InputError(where + ": 'robots' is missing");
  plan.robots = string_list(root["robots"], where + ": robots");
  auto robots = robot_names();
  for (const std::string& name : particle_task_names()) robots.push_back(name);  // simple_spread
  for (const auto& r : plan.robots) {
    if (std::find(robots.begin(), robots.end(), r) == robots.end()) {
      fail_unknown_in(where, "robot", r, robots);
    }
  }
  plan.methods =
      root["methods"] ? string_list(root["methods"], where + ": methods") : paper_method_names();
  for (const auto& m : plan.methods) {
    const auto valid = method_names();
    if (std::find(valid.begin(), valid.end(), m) == valid.end()) {
      fail_unknown_in(where, "method", m, valid);
    }
  }

  if (!root["seeds"]) throw InputError(where + ": 'seeds' is missing (a count N or a list)");
  const YAML::Node seeds = root["seeds"];
  if (seeds.IsScalar()) {
    const std::uint64_t n = to_uint(seeds, where + ": seeds");
    if (n == 0) throw InputError(where + ": seeds must be at least 1");
    if (n > kMaxPlanSeeds) {
      throw InputError(where + ": seeds = " + std::to_string(n) + " is out of range (valid: 1 .. " +
                       std::to_string(kMaxPlanSeeds) + ")");
    }
    for (std::uint64_t s = 1; s <= n; ++s) plan.seeds.push_back(s);
  } else if (seeds.IsSequence()) {
    if (seeds.size() > kMaxPlanSeeds) {
      throw InputError(where + ": seeds lists " + std::to_string(seeds.size()) +
                       " seeds (valid: at most " + std::to_string(kMaxPlanSeeds) + ")");
    }
    for (const auto& s : seeds) plan.seeds.push_back(to_uint(s, where + ": seeds"));
    std::set<std::uint64_t> unique(plan.seeds.begin(), plan.seeds.end());
    if (plan.seeds.empty() || unique.size() != plan.seeds.size()) {
      throw InputError(where + ": seeds must be a non-empty list without repeats");
    }
  } else {
    throw InputError(where + ": seeds must be a count N (seeds 1..N) or a list");
  }

  if (root["variants"]) {
    const YAML::Node variants = root["variants"];
    if (!variants.IsMap()) {
      throw InputError(where + ": variants must map names to config overrides");
    }
    for (const auto& kv : variants) {
      StudyVariant v;
      v.name = kv.first.as<std::string>();
      const std::string vwhere = where + ": variant '" + v.name + "'";
      if (v.name.empty() || v.name.find('/') != std::string::npos) {
        throw InputError(vwhere + ": a variant name must be non-empty and hold no '/'");
      }
      YAML::Node overrides = YAML::Clone(kv.second);
      if (overrides.IsMap() && overrides["base"]) {
        v.base = overrides["base"].as<std::string>();
        overrides.remove("base");
      }
      v.config_yaml = overrides_yaml(overrides, vwhere);
      for (const auto& other : plan.variants) {
        if (other.name == v.name) throw InputError(vwhere + ": appears twice");
      }
      plan.variants.push_back(v);
    }
  }
  if (root["base"]) plan.base = root["base"].as<std::string>();
  if (const YAML::Node keep = root["keep_checkpoints"]) {
    bool value = true;
    if (!keep.IsScalar() || !YAML::convert<bool>::decode(keep, value)) {
      throw InputError(where +
                       ": keep_checkpoints must be true or false (false: a recorded "
                       "unit's run folder loses its checkpoint.h5)");
    }
    plan.keep_checkpoints = value;
  }
  if (root["set"]) plan.set_yaml = overrides_yaml(root["set"], where + ": set");
  if (root["budget"]) {
    const YAML::Node budget = root["budget"];
    if (!budget.IsMap()) throw InputError(where + ": budget must map robots to config keys");
    for (const auto& kv : budget) {
      const std::string robot = kv.first.as<std::string>();
      if (std::find(plan.robots.begin(), plan.robots.end(), robot) == plan.robots.end()) {
        fail_unknown_in(where + ": budget", "robot (not in robots)", robot, plan.robots);
      }
      plan.budget_yaml[robot] = overrides_yaml(kv.second, where + ": budget." + robot);
    }
  }

  if (root["generalisation"] && !root["generalisation"].IsNull()) {
    const YAML::Node g = root["generalisation"];
    const std::string gwhere = where + ": generalisation";
    if (!g.IsMap()) throw InputError(gwhere + ": expected a mapping");
    check_keys(g, generalisation_keys(), gwhere);
    plan.has_generalisation = true;
    StudyGeneralisation& gen = plan.generalisation;
    gen.perturbations = g["perturbations"]
                            ? string_list(g["perturbations"], gwhere + ".perturbations")
                            : perturbation_names();
    for (const auto& p : gen.perturbations) {
      const auto valid = perturbation_names();
      if (std::find(valid.begin(), valid.end(), p) == valid.end()) {
        fail_unknown_in(gwhere, "perturbation", p, valid);
      }
      gen.multipliers[p] = default_multipliers(p);
    }
    if (g["multipliers"]) {
      if (!g["multipliers"].IsMap()) {
        throw InputError(gwhere + ".multipliers: expected perturbation: [m1, m2, ...]");
      }
      for (const auto& kv : g["multipliers"]) {
        const std::string p = kv.first.as<std::string>();
        if (!gen.multipliers.count(p))
          fail_unknown_in(gwhere + ".multipliers", "perturbation", p, gen.perturbations);
        std::vector<double> values;
        if (!kv.second.IsSequence() || kv.second.size() == 0) {
          throw InputError(gwhere + ".multipliers." + p + ": expected a non-empty list");
        }
        for (const auto& m : kv.second) {
          values.push_back(to_double(m, gwhere + ".multipliers." + p));
          make_perturbation(p, values.back());  // checks the range
        }
        gen.multipliers[p] = values;
      }
    }
    if (g["episodes"]) {
      const std::uint64_t e = to_uint(g["episodes"], gwhere + ".episodes");
      if (e < 1 || e > 100000) throw InputError(gwhere + ".episodes must be in 1..100000");
      gen.episodes = static_cast<int>(e);
    }
    if (g["elites"]) gen.elites = to_uint(g["elites"], gwhere + ".elites");
    if (g["selection"]) {
      const std::string sel = g["selection"].IsScalar() ? g["selection"].as<std::string>() : "";
      if (sel != "top" && sel != "spread") {
        fail_unknown_in(gwhere + ".selection", "elite selection", sel, {"top", "spread"});
      }
      gen.spread = sel == "spread";
      if (gen.spread && gen.elites == 0) {
        throw InputError(gwhere + ": selection spread needs elites >= 1 (0 = every elite)");
      }
    }
  }

  if (root["correction"] && !root["correction"].IsNull()) {
    const YAML::Node c = root["correction"];
    const std::string cwhere = where + ": correction";
    if (!c.IsMap()) throw InputError(cwhere + ": expected a mapping such as {episodes: 8}");
    check_keys(c, {"episodes", "max_step_share"}, cwhere);
    if (c["max_step_share"]) {
      const double share = to_double(c["max_step_share"], cwhere + ".max_step_share");
      if (!(share >= 0.0 && share <= 1000.0)) {
        throw InputError(cwhere + ".max_step_share must be in [0, 1000] (0 = no cap)");
      }
      plan.correction.max_step_share = share;
    }
    plan.has_correction = true;
    auto episodes = [&](const YAML::Node& n, const std::string& w) {
      const std::uint64_t e = to_uint(n, w);
      if (e < 1 || e > 10000) throw InputError(w + " must be in 1..10000");
      return static_cast<int>(e);
    };
    const YAML::Node e = c["episodes"];
    if (e && e.IsMap()) {
      for (const auto& kv : e) {
        const std::string robot = kv.first.as<std::string>();
        if (robot == "default") {
          plan.correction.episodes = episodes(kv.second, cwhere + ".episodes.default");
          continue;
        }
        if (std::find(plan.robots.begin(), plan.robots.end(), robot) == plan.robots.end()) {
          fail_unknown_in(cwhere + ".episodes", "robot (not in robots)", robot, plan.robots);
        }
        plan.correction.robot_episodes[robot] = episodes(kv.second, cwhere + ".episodes." + robot);
      }
    } else if (e) {
      plan.correction.episodes = episodes(e, cwhere + ".episodes");
    }
  }
  return plan;
}

std::vector<StudyUnit> study_units(const StudyPlan& plan) {
  std::vector<StudyVariant> variants = plan.variants;
  if (variants.empty()) variants.push_back({});
  std::vector<StudyUnit> units;
  for (std::uint64_t seed : plan.seeds) {
    for (const auto& robot : plan.robots) {
      for (const auto& method : plan.methods) {
        for (const auto& variant : variants) {
          StudyUnit u;
          u.robot = robot;
          u.method = method;
          u.variant = variant.name;
          u.seed = seed;
          const std::string where = "plan '" + plan.path + "', unit " + u.id();
          ExperimentConfig cfg;
          std::string base = variant.base.empty() ? plan.base : variant.base;
          if (!base.empty()) {
            base = replace_all(base, "{robot}", robot);
            base = replace_all(base, "{method}", method);
            base = replace_all(base, "{variant}", variant.name);
            base = plan_relative(plan, base);
            try {
              apply_config_file(base, &cfg);
            } catch (const InputError& e) {
              throw InputError(where + ": " + e.what());
            }
          }
          try {
            apply_config_yaml(plan.set_yaml, where + ": set", &cfg);
            const auto it = plan.budget_yaml.find(robot);
            if (it != plan.budget_yaml.end()) {
              apply_config_yaml(it->second, where + ": budget." + robot, &cfg);
            }
            apply_config_yaml(variant.config_yaml, where + ": variant " + variant.name, &cfg);
            cfg.env = robot;
            cfg.task.clear();
            cfg.method = method;
            cfg.seed = seed;
            validate_config(&cfg);
          } catch (const InputError& e) {
            const std::string msg = e.what();
            throw InputError(msg.rfind(where, 0) == 0 ? msg : where + ": " + msg);
          }
          u.config = cfg;
          units.push_back(std::move(u));
        }
      }
    }
  }
  return units;
}

std::vector<StudyUnit> filter_units(const std::vector<StudyUnit>& units,
                                    const std::string& pattern) {
  if (pattern.empty()) return units;
  std::vector<StudyUnit> out;
  for (const auto& u : units) {
    if (glob_match(pattern, u.id())) out.push_back(u);
  }
  if (out.empty()) {
    throw InputError("--only '" + pattern + "' matches no unit of the plan (units look like " +
                     units.front().id() + ")");
  }
  return out;
}

}  // namespace mixme
