#include "mixme/study/study_units.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "mixme/core/text_file.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A YAML node as JSON in its own key order, every scalar as the text the plan holds (the
// report shows settings as written).
Json as_written(const YAML::Node& node) {
  if (!node || node.IsNull()) return nullptr;
  if (node.IsScalar()) return node.Scalar();
  Json out = node.IsMap() ? Json::object() : Json::array();
  for (const auto& item : node) {
    if (node.IsMap()) {
      out[item.first.Scalar()] = as_written(item.second);
    } else {
      out.push_back(as_written(item));
    }
  }
  return out;
}

Json as_written(const std::string& yaml) {
  return yaml.empty() ? Json::object() : as_written(YAML::Load(yaml));
}

}  // namespace

std::string study_units_json(const StudyPlan& plan) {
  const std::string text = read_text_file(plan.path, "study plan '" + plan.path + "'");
  const YAML::Node root = YAML::Load(text);
  Json j;
  j["format"] = 1;
  j["name"] = plan.name;
  j["description"] = plan.description;
  j["robots"] = plan.robots;
  j["methods"] = plan.methods;
  j["seeds"] = plan.seeds;
  Json variants = Json::array();
  Json variant_settings = Json::object();
  for (const auto& v : plan.variants) {
    variants.push_back(v.name);
    variant_settings[v.name] = as_written(v.config_yaml);
  }
  j["variants"] = variants;
  j["variant_settings"] = variant_settings;
  j["set"] = as_written(plan.set_yaml);
  j["budget"] = as_written(root["budget"]);
  j["generalisation"] = as_written(root["generalisation"]);
  j["perturbations"] =
      plan.has_generalisation ? Json(plan.generalisation.perturbations) : Json::array();
  Json units = Json::array();
  for (const StudyUnit& u : study_units(plan)) {
    const ExperimentConfig& c = u.config;
    units.push_back({{"id", u.id()},
                     {"robot", u.robot},
                     {"method", u.method},
                     {"variant", u.variant},
                     {"seed", u.seed},
                     {"iterations", c.iterations},
                     {"batch_size", c.batch_size},
                     {"episode_length", c.episode_length},
                     {"hidden", c.policy_hidden},
                     {"reset_states", c.reset_states}});
  }
  j["units"] = units;
  j["plan_text"] = text;
  return j.dump(2) + "\n";
}

std::string write_study_units(const StudyPlan& plan, const std::string& results_dir) {
  const std::string doc = study_units_json(plan);
  fs::create_directories(results_dir);
  const fs::path path = fs::path(results_dir) / "units.json";
  const fs::path tmp = fs::path(results_dir) / ("units.json.tmp-" + std::to_string(getpid()));
  write_file_atomically(tmp.string(), doc);
  fs::rename(tmp, path);
  return path.string();
}

}  // namespace mixme
