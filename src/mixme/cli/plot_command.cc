// `mixme plot`: runs python/mixme_plot.py with Debian's python (matplotlib, pandas, h5py).

#include <filesystem>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/python_script.h"
#include "mixme/core/error.h"

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPlotKinds = {"curves", "archive", "relative", "generalisation",
                                             "policy-size"};

struct PlotOptions {
  std::string kind = "curves";
  std::vector<std::string> runs;
  std::string out;
  std::string name;
  std::string x = "auto";
  std::string group_by = "method";
  std::string baseline = "single";
  std::string metric = "qd_score";
  int nested_bins = 5;
  std::string formats = "png,svg";
  std::string python;
};

void run_plot(const PlotOptions& o) {
  bool known = false;
  for (const std::string& k : kPlotKinds) known = known || k == o.kind;
  if (!known) fail_unknown("--kind", o.kind, kPlotKinds);
  for (const std::string& run : o.runs) {
    if (!fs::exists(run)) throw InputError("--runs: '" + run + "' does not exist");
  }
  if (o.nested_bins < 1) {
    throw InputError("--nested-bins must be at least 1 (got " + std::to_string(o.nested_bins) +
                     ")");
  }
  std::vector<std::string> args = {python_interpreter(o.python),
                                   find_python_script("mixme_plot.py").string(),
                                   "--kind",
                                   o.kind,
                                   "--out",
                                   o.out,
                                   "--x",
                                   o.x,
                                   "--group-by",
                                   o.group_by,
                                   "--baseline",
                                   o.baseline,
                                   "--metric",
                                   o.metric,
                                   "--formats",
                                   o.formats,
                                   "--nested-bins",
                                   std::to_string(o.nested_bins)};
  if (!o.name.empty()) args.insert(args.end(), {"--name", o.name});
  args.push_back("--runs");
  args.insert(args.end(), o.runs.begin(), o.runs.end());
  run_python_script(args, "mixme plot: ", "plotting script");
}

}  // namespace

void add_plot_options(CLI::App* cmd) {
  PlotOptions* options = bind_command(cmd, run_plot);
  cmd->add_option("--kind", options->kind,
                  "curves | archive | relative | generalisation | policy-size")
      ->capture_default_str();
  cmd->add_option("--runs", options->runs,
                  "run folders, folders of runs, or (generalisation) CSV files")
      ->required();
  cmd->add_option("--out", options->out, "output folder")->required();
  cmd->add_option("--name", options->name, "file name stem (default: the kind)");
  cmd->add_option("--x", options->x, "curves: x axis (auto, env_steps, evaluations, iteration)")
      ->capture_default_str();
  cmd->add_option("--group-by", options->group_by, "curves: config key that names a line")
      ->capture_default_str();
  cmd->add_option("--baseline", options->baseline, "relative: the baseline method")
      ->capture_default_str();
  cmd->add_option("--metric", options->metric, "relative, policy-size: metrics.csv column")
      ->capture_default_str();
  cmd->add_option("--nested-bins", options->nested_bins,
                  "archive: bins per dimension of the 4-D nested grid")
      ->capture_default_str();
  cmd->add_option("--formats", options->formats, "comma-separated image formats")
      ->capture_default_str();
  cmd->add_option("--python", options->python,
                  "python3 with matplotlib (default $MIXME_PYTHON or /usr/bin/python3)");
}

}  // namespace mixme::cli
