// `mixme render`: an elite's episode from a run's checkpoint as a video and/or PNG frames,
// rendered headless (OSMesa + MuJoCo's renderer) and encoded with ffmpeg. Without
// MIXME_WITH_RENDER (OSMesa missing at configure time) the command exists and says so.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"

#ifdef MIXME_WITH_RENDER
#include <fmt/format.h>

#include <cmath>

#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/policy/team_policy.h"
#include "mixme/render/episode_video.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"
#endif

namespace mixme::cli {
namespace {

struct RenderCommandOptions {
  std::string run;
  std::int64_t cell = -1;
  bool best = false;
  std::string out;
  std::string frames_dir;
  int width = 640;
  int height = 480;
  double fps = 0.0;
  int length = 0;
  std::uint64_t episode = 0;
  double gravity = 1.0;
  double leg_strength = 1.0;
  double distance = 0.0;
  double azimuth = 90.0;
  double elevation = -15.0;
};

#ifdef MIXME_WITH_RENDER

namespace fs = std::filesystem;

std::string join_sizes(const std::vector<std::size_t>& sizes) {
  std::string s;
  for (std::size_t i = 0; i < sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(sizes[i]);
  return "[" + s + "]";
}

void run_render(const RenderCommandOptions& o) {
  if (o.out.empty() && o.frames_dir.empty()) {
    throw InputError("give --out VIDEO (e.g. elite.mp4) and/or --frames-dir DIR");
  }
  if (!fs::is_directory(o.run)) throw InputError("--run: run folder '" + o.run + "' not found");
  const fs::path ckpt_path = fs::path(o.run) / "checkpoint.h5";
  if (!fs::exists(ckpt_path)) {
    throw InputError("--run: '" + o.run +
                     "' has no checkpoint.h5 (is it a run folder of "
                     "`mixme train --out`?)");
  }
  const Checkpoint ckpt = read_checkpoint(ckpt_path.string());
  const ExperimentConfig cfg = config_from_yaml(ckpt.config_yaml, ckpt_path.string() + " /config");
  if (!cfg.is_robot()) {
    throw InputError("run '" + o.run + "' optimised the benchmark task '" + cfg.task +
                     "'; only robot runs can be rendered (env: " + join_choices(robot_names()) +
                     ")");
  }

  // Which elite.
  std::int64_t cell = o.cell;
  if (o.cell >= 0 && o.best) throw InputError("give either --cell K or --best, not both");
  if (o.cell < 0) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < ckpt.num_cells; ++c) {
      if (ckpt.filled[c] && ckpt.fitness[c] > best) {
        best = ckpt.fitness[c];
        cell = static_cast<std::int64_t>(c);
      }
    }
    if (cell < 0) throw InputError("the archive of '" + o.run + "' is empty");
  }
  if (static_cast<std::size_t>(cell) >= ckpt.num_cells) {
    throw InputError(fmt::format("--cell {} out of range: the archive has cells 0..{}", cell,
                                 ckpt.num_cells - 1));
  }
  if (!ckpt.filled[cell]) throw InputError(fmt::format("--cell {} is empty", cell));

  // The robot, views and policy of the run's config.
  RobotOptions robot_options;
  robot_options.contact_forces = cfg.contact_forces;
  robot_options.perturbation.gravity = o.gravity;
  robot_options.perturbation.leg_strength = o.leg_strength;
  robot_options.partition = cfg.partition;
  const std::unique_ptr<Robot> robot = make_robot(cfg.env, robot_options);
  const std::vector<std::size_t> hidden(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
  TeamPolicy policy(robot->model(), agent_views(*robot, cfg.method == "single", cfg.partition),
                    hidden);
  if (policy.layout().agent_sizes() != ckpt.agent_sizes) {
    throw InputError("checkpoint agent sizes " + join_sizes(ckpt.agent_sizes) +
                     " differ from the policy its config describes " +
                     join_sizes(policy.layout().agent_sizes()) + " (env " + cfg.env + ", method " +
                     cfg.method + ")");
  }
  std::vector<Gene> team(policy.layout().total());
  for (std::size_t i = 0; i < ckpt.agent_sizes.size(); ++i) {
    const std::size_t size = ckpt.agent_sizes[i];
    std::copy_n(ckpt.agents[i].begin() + cell * size, size,
                team.begin() + policy.layout().agent_offset(i));
  }

  EpisodeOptions episode;
  episode.length = o.length > 0 ? o.length : static_cast<int>(cfg.episode_length);
  episode.seed = ckpt.seed;
  episode.cell = static_cast<std::uint64_t>(cell);
  episode.episode = o.episode;
  EpisodeVideoOptions video;
  video.output.video_path = o.out;
  video.output.frames_dir = o.frames_dir;
  video.output.width = o.width;
  video.output.height = o.height;
  video.output.fps = o.fps;
  if (const char* ffmpeg = std::getenv("MIXME_FFMPEG")) video.output.ffmpeg = ffmpeg;
  video.camera.distance = o.distance;
  video.camera.azimuth = o.azimuth;
  video.camera.elevation = o.elevation;
  const EpisodeSummary summary = render_episode(*robot, policy, team.data(), episode, video);

  std::cout << fmt::format(
      "{} {} cell {} (archived fitness {:.4f}): {} steps, return {:.4f}{}, {} frames", cfg.env,
      cfg.method, cell, ckpt.fitness[cell], summary.steps, summary.total_reward,
      summary.terminated ? " (terminated)" : "", summary.steps + 1);
  if (!o.out.empty()) std::cout << " -> " << o.out;
  if (!o.frames_dir.empty()) std::cout << " -> " << o.frames_dir << "/frame_*.png";
  std::cout << '\n';
}

#else

void run_render(const RenderCommandOptions&) {
  throw InputError(
      "this mixme was built without offscreen rendering (OSMesa was not found "
      "when it was configured); install libosmesa6-dev, reconfigure with "
      "-DMIXME_WITH_RENDER=ON and rebuild");
}

#endif

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Video / PNG frames of an elite's episode (headless OSMesa + ffmpeg)");
  cmd->add_option("--run", o->run, "run folder (with checkpoint.h5)")->required();
  auto* cell = cmd->add_option("--cell", o->cell, "archive cell of the elite")
                   ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()));
  auto* best = cmd->add_flag("--best", o->best, "the best elite (default if --cell is not given)");
  cell->excludes(best);
  cmd->add_option("--out", o->out,
                  "video file (.mp4 = H.264; other extensions as ffmpeg "
                  "infers them)");
  cmd->add_option("--frames-dir", o->frames_dir, "also write PNG frames frame_00000.png, ...");
  cmd->add_option("--width", o->width, "image width")
      ->check(whole_number(1, 16384))
      ->capture_default_str();
  cmd->add_option("--height", o->height, "image height")
      ->check(whole_number(1, 16384))
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per second (0 = real time, 1 / control dt)")
      ->check(number_in(0.0, 10000.0))
      ->capture_default_str();
  cmd->add_option("--length", o->length, "control steps at most (0 = the run's episode_length)")
      ->check(whole_number(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_option("--episode", o->episode,
                  "initial-state stream: Rng::stream(seed, kEvaluation, cell, episode)")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--gravity", o->gravity, "gravity multiplier")
      ->check(number_in(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--leg-strength", o->leg_strength, "dysfunction-leg gear multiplier")
      ->check(number_in(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--distance", o->distance, "camera distance (0 = 3 x the robot's radius)")
      ->check(number_in(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--azimuth", o->azimuth, "camera azimuth (degrees)")
      ->check(number_in(-1e6, 1e6))
      ->capture_default_str();
  cmd->add_option("--elevation", o->elevation, "camera elevation (degrees)")
      ->check(number_in(-1e6, 1e6))
      ->capture_default_str();
  cmd->callback([o] { run_render(*o); });
}

}  // namespace mixme::cli
