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
  ViewOptions view;  // --cells, --replays, --episode, --length
  bool force = false;
};

void run_view(const ViewCommand& c) {
  check_output_file(c.out, c.force, "--out");
  const StoredRun run = load_run(c.run);
  const ViewPage page = view_page(run, c.view);
  write_file_atomically(c.out, page.html);
  std::printf("wrote %s: %.2f MB (three.js %.2f MB, %zu replays %.2f MB), cells", c.out.c_str(),
              page.html.size() / 1e6, page.library_bytes / 1e6, page.replay_cells.size(),
              page.replay_bytes / 1e6);
  for (const CellIndex cell : page.replay_cells) std::printf(" %lld", static_cast<long long>(cell));
  std::printf("\n");
}

struct StudyViewCommand {
  StudyViewCommand() { study.replays.replays = 4; }
  std::string plan;
  std::string out;
  StudyViewOptions study;  // --results, --runs, --seed, --replays, --length
  bool force = false;
};

void run_study_view(const StudyViewCommand& c) {
  check_output_file(c.out, c.force, "--out");
  const StudyViewPage page = study_view_page(c.plan, c.study);
  write_file_atomically(c.out, page.html);
  std::printf(
      "wrote %s: %.2f MB (replays %.2f MB); %zu runs with archives and replays, %zu from recorded "
      "results only, %zu missing\n",
      c.out.c_str(), page.html.size() / 1e6, page.replay_bytes / 1e6, page.runs, page.results_only,
      page.missing);
}

}  // namespace

void add_study_view_options(CLI::App* cmd) {
  StudyViewCommand* c = bind_command(cmd, run_study_view);
  cmd->add_option("--plan", c->plan, "the study plan (YAML)")->required();
  add_output_file_options(cmd, "--out", &c->out, "the HTML file to write", &c->force)->required();
  cmd->add_option("--results", c->study.results_dir,
                  "recorded results (default results/<plan name>)");
  cmd->add_option("--runs", c->study.runs_dir, "run folders (default runs/<plan name>)");
  cmd->add_option("--seed", c->study.seed,
                  "the seed shown per robot and method (default: the first with a run folder)")
      ->check(whole_number(1, std::numeric_limits<std::uint64_t>::max()));
  add_whole_option(cmd, "--replays", &c->study.replays.replays,
                   "replays per shown run (the best elite first)", 1, 10000);
  add_whole_option(cmd, "--length", &c->study.replays.length,
                   "control steps per replay at most (0: the run's episode_length)", 0, 1000000);
}

void add_view_options(CLI::App* cmd) {
  ViewCommand* c = bind_command(cmd, run_view);
  add_run_option(cmd, &c->run);
  add_output_file_options(cmd, "--out", &c->out, "the HTML file to write", &c->force)->required();
  cmd->add_option("--cells", c->view.cells,
                  "replay these cells too (repeatable; the best elite is always replayed)")
      ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_whole_option(cmd, "--replays", &c->view.replays,
                   "replays in all: the best, --cells, then elites spread over the archive", 1,
                   100000);
  add_whole_option(cmd, "--episode", &c->view.episode,
                   "the episode index of the initial states (mixme eval's first episode: 0)", 0,
                   std::numeric_limits<std::uint64_t>::max());
  add_whole_option(cmd, "--length", &c->view.length,
                   "control steps per replay at most (0: the run's episode_length)", 0, 1000000);
}

}  // namespace mixme::cli
