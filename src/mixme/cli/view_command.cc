// `mixme view`: a run's archive explorer as one self-contained HTML file (mixme/view/page.h):
// the archive map, replays of elites in 3D, learning and generalisation curves.

#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/view/page.h"

namespace mixme::cli {
namespace {

struct ViewCommand {
  std::string run;
  std::string out;
  std::vector<CellIndex> cells;
  std::size_t replays = 16;
  std::uint64_t episode = 0;
  int length = 0;
  bool force = false;
};

void run_view(const ViewCommand& c) {
  check_output_file(c.out, c.force, "--out");
  const StoredRun run = load_run(c.run);
  ViewOptions options;
  options.cells = c.cells;
  options.replays = c.replays;
  options.episode = c.episode;
  options.length = c.length;
  const ViewPage page = view_page(run, options);
  write_file_atomically(c.out, page.html);
  std::printf("wrote %s: %.2f MB (three.js %.2f MB, %zu replays %.2f MB), cells", c.out.c_str(),
              page.html.size() / 1e6, page.library_bytes / 1e6, page.replay_cells.size(),
              page.replay_bytes / 1e6);
  for (const CellIndex cell : page.replay_cells) std::printf(" %lld", static_cast<long long>(cell));
  std::printf("\n");
}

struct StudyViewCommand {
  std::string plan;
  std::string out;
  std::string results_dir, runs_dir;
  std::uint64_t seed = 0;
  std::size_t replays = 4;
  int length = 0;
  bool force = false;
};

void run_study_view(const StudyViewCommand& c) {
  check_output_file(c.out, c.force, "--out");
  StudyViewOptions options;
  options.results_dir = c.results_dir;
  options.runs_dir = c.runs_dir;
  options.seed = c.seed;
  options.replays.replays = c.replays;
  options.replays.length = c.length;
  const StudyViewPage page = study_view_page(c.plan, options);
  write_file_atomically(c.out, page.html);
  std::printf(
      "wrote %s: %.2f MB (replays %.2f MB); %zu runs with archives and replays, %zu from recorded "
      "results only, %zu missing\n",
      c.out.c_str(), page.html.size() / 1e6, page.replay_bytes / 1e6, page.runs,
      page.results_only, page.missing);
}

}  // namespace

void add_study_view_command(CLI::App& study) {
  auto c = std::make_shared<StudyViewCommand>();
  CLI::App* cmd = study.add_subcommand(
      "view",
      "write a study's explorer: one offline HTML file, a tab per robot with its methods' "
      "archives (one colour scale), replays and curves side by side");
  cmd->add_option("--plan", c->plan, "the study plan (YAML)")->required();
  cmd->add_option("--out", c->out, "the HTML file to write")->required();
  cmd->add_option("--results", c->results_dir, "recorded results (default results/<plan name>)");
  cmd->add_option("--runs", c->runs_dir, "run folders (default runs/<plan name>)");
  cmd->add_option("--seed", c->seed,
                  "the seed shown per robot and method (default: the first with a run folder)")
      ->check(whole_number(1, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--replays", c->replays, "replays per shown run (the best elite first)")
      ->check(whole_number(1, 10000))
      ->capture_default_str();
  cmd->add_option("--length", c->length, "control steps per replay at most (0: the run's episode_length)")
      ->check(whole_number(0, 1000000))
      ->capture_default_str();
  cmd->add_flag("--force", c->force, "overwrite --out if it exists");
  cmd->callback([c] { run_study_view(*c); });
}

void add_view_command(CLI::App& app) {
  auto c = std::make_shared<ViewCommand>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "write a run's archive explorer: one offline HTML file (archive map, click a cell to "
      "watch its team's replay in 3D, learning curves)");
  cmd->add_option("--run", c->run, "run folder (with checkpoint.h5)")->required();
  cmd->add_option("--out", c->out, "the HTML file to write")->required();
  cmd->add_option("--cells", c->cells,
                  "replay these cells too (repeatable; the best elite is always replayed)")
      ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--replays", c->replays,
                  "replays in all: the best, --cells, then elites spread over the archive")
      ->check(whole_number(1, 100000))
      ->capture_default_str();
  cmd->add_option("--episode", c->episode,
                  "the episode index of the initial states (mixme eval's first episode: 0)")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--length", c->length, "control steps per replay at most (0: the run's episode_length)")
      ->check(whole_number(0, 1000000))
      ->capture_default_str();
  cmd->add_flag("--force", c->force, "overwrite --out if it exists");
  cmd->callback([c] { run_view(*c); });
}

}  // namespace mixme::cli
