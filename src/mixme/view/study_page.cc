// `mixme study view` (page.h: study_view_page): a study plan's robots, each with its methods'
// archives, replays and curves side by side.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/study/study_plan.h"
#include "mixme/view/page.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) { return read_own_file_or_empty(p.string()); }

// generalise_<perturbation>.csv files of a folder, perturbation -> text.
json generalise_csvs(const fs::path& dir) {
  json out = json::object();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  std::vector<fs::path> csvs;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("generalise_", 0) == 0 && entry.path().extension() == ".csv") {
      csvs.push_back(entry.path());
    }
  }
  std::sort(csvs.begin(), csvs.end());
  for (const auto& p : csvs) out[p.stem().string().substr(11)] = read_text(p);
  return out;
}

}  // namespace

StudyViewPage study_view_page(const std::string& plan_path, const StudyViewOptions& options) {
  const StudyPlan plan = read_study_plan(plan_path);
  const std::vector<StudyUnit> units = study_units(plan);
  const fs::path results =
      options.results_dir.empty() ? fs::path("results") / plan.name : fs::path(options.results_dir);
  const fs::path runs =
      options.runs_dir.empty() ? fs::path("runs") / plan.name : fs::path(options.runs_dir);
  if (options.seed != 0 &&
      std::find(plan.seeds.begin(), plan.seeds.end(), options.seed) == plan.seeds.end()) {
    throw InputError("--seed " + std::to_string(options.seed) + " is not a seed of plan " +
                     plan_path);
  }

  StudyViewPage page;
  json robots = json::array();
  for (const std::string& robot : plan.robots) {
    // (method, variant) in plan order: the order units of one seed come in
    std::vector<std::pair<std::string, std::string>> columns;
    std::map<std::pair<std::string, std::string>, std::vector<const StudyUnit*>> by_column;
    for (const StudyUnit& u : units) {
      if (u.robot != robot) continue;
      const auto key = std::make_pair(u.method, u.variant);
      if (!by_column.count(key)) columns.push_back(key);
      by_column[key].push_back(&u);
    }
    json entries = json::array();
    for (const auto& key : columns) {
      const StudyUnit* chosen = nullptr;  // the unit shown: its run folder, else its results
      for (const StudyUnit* u : by_column[key]) {
        if (options.seed != 0 ? u->seed == options.seed
                              : fs::exists(runs / u->id() / "checkpoint.h5")) {
          chosen = u;
          break;
        }
      }
      if (chosen == nullptr) {  // no run folder: the first recorded unit
        for (const StudyUnit* u : by_column[key]) {
          if (fs::exists(results / u->id() / "summary.json")) {
            chosen = u;
            break;
          }
        }
      }
      json e;
      e["label"] = key.first + (key.second.empty() ? "" : "-" + key.second);
      e["run"] = nullptr;
      if (chosen == nullptr) {
        e["unit"] = robot + "/" + e["label"].get<std::string>();
        e["note"] = "no run folder and no recorded results";
        ++page.missing;
        entries.push_back(std::move(e));
        continue;
      }
      e["unit"] = chosen->id();
      e["seed"] = chosen->seed;
      const fs::path run_dir = runs / chosen->id();
      const fs::path result_dir = results / chosen->id();
      if (fs::exists(run_dir / "checkpoint.h5")) {
        const StoredRun run = load_run(run_dir.string());
        ViewPage stats;
        e["run"] = view_run_data(run, options.replays, &stats);
        page.replay_bytes += stats.replay_bytes;
        ++page.runs;
      } else if (fs::exists(result_dir / "summary.json")) {
        e["metrics_csv"] = read_text(result_dir / "metrics.csv");
        e["generalise_csv"] = generalise_csvs(result_dir);
        e["note"] = "recorded results only (no run folder " + run_dir.string() +
                    "): curves, no archive or replays";
        ++page.results_only;
      } else {
        e["note"] = "unit not run yet";
        ++page.missing;
      }
      if (fs::exists(result_dir / "summary.json")) {
        try {
          e["summary"] = json::parse(read_text(result_dir / "summary.json"));
        } catch (const json::exception&) {
          e["summary"] = nullptr;
        }
      }
      entries.push_back(std::move(e));
    }
    robots.push_back({{"robot", robot}, {"entries", std::move(entries)}});
  }
  json data = {{"study",
                {{"name", plan.name},
                 {"description", plan.description},
                 {"plan", fs::absolute(plan_path).lexically_normal().string()},
                 {"results", fs::absolute(results).lexically_normal().string()},
                 {"runs", fs::absolute(runs).lexically_normal().string()}}},
               {"robots", std::move(robots)}};
  page.html = view_html(data, nullptr);
  return page;
}

}  // namespace mixme
