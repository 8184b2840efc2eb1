// `mixme render`: an elite's episode from a run's checkpoint as a video and/or PNG frames,
// rendered headless (OSMesa + MuJoCo's renderer) and encoded with ffmpeg. Without
// MIXME_WITH_RENDER (OSMesa missing at configure time) the command exists and says so.

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"

#ifdef MIXME_WITH_RENDER
#include <fmt/format.h>

#include "mixme/experiment/reevaluate.h"
#include "mixme/particles/particle_task.h"
#include "mixme/render/elite_video.h"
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

void run_render(const RenderCommandOptions& o) {
  if (o.out.empty() && o.frames_dir.empty()) {
    throw InputError("give --out VIDEO (e.g. elite.mp4) and/or --frames-dir DIR");
  }
  const StoredRun run = load_run(o.run);
  if (is_particle_task(run.config.env)) {
    throw InputError("run '" + o.run + "' trained " + run.config.env +
                     ", the particle world: render draws the MuJoCo robots only");
  }
  EliteVideoRequest request;
  request.cell = o.cell;
  request.episode = o.episode;
  request.length = o.length;
  request.perturbation.gravity = o.gravity;
  request.perturbation.leg_strength = o.leg_strength;
  request.video.output.video_path = o.out;
  request.video.output.frames_dir = o.frames_dir;
  request.video.output.width = o.width;
  request.video.output.height = o.height;
  request.video.output.fps = o.fps;
  if (const char* ffmpeg = std::getenv("MIXME_FFMPEG")) request.video.output.ffmpeg = ffmpeg;
  request.video.camera.distance = o.distance;
  request.video.camera.azimuth = o.azimuth;
  request.video.camera.elevation = o.elevation;
  const EliteVideo video = render_stored_elite(run, request);

  const EpisodeSummary& summary = video.summary;
  std::cout << fmt::format(
      "{} {} cell {} (archived fitness {:.4f}): {} steps, return {:.4f}{}, {} frames",
      run.config.env, run.config.method, video.cell, video.archived_fitness, summary.steps,
      summary.total_reward, summary.terminated ? " (terminated)" : "", summary.steps + 1);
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

void add_render_options(CLI::App* cmd) {
  RenderCommandOptions* o = bind_command(cmd, run_render);
  add_run_option(cmd, &o->run);
  auto* cell = cmd->add_option("--cell", o->cell, "archive cell of the elite")
                   ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()));
  auto* best = cmd->add_flag("--best", o->best, "the best elite (default if --cell is not given)");
  cell->excludes(best);
  cmd->add_option("--out", o->out,
                  "video file (.mp4 = H.264; other extensions as ffmpeg "
                  "infers them)");
  cmd->add_option("--frames-dir", o->frames_dir, "also write PNG frames frame_00000.png, ...");
  add_whole_option(cmd, "--width", &o->width, "image width", 1, 16384);
  add_whole_option(cmd, "--height", &o->height, "image height", 1, 16384);
  add_number_option(cmd, "--fps", &o->fps, "frames per second (0 = real time, 1 / control dt)", 0.0,
                    10000.0);
  add_whole_option(cmd, "--length", &o->length,
                   "control steps at most (0 = the run's episode_length)", 0,
                   std::numeric_limits<int>::max());
  add_whole_option(cmd, "--episode", &o->episode,
                   "initial-state stream: Rng::stream(seed, kEvaluation, cell, episode)", 0,
                   std::numeric_limits<std::uint64_t>::max());
  add_number_option(cmd, "--gravity", &o->gravity, "gravity multiplier", 0.0, 1000.0);
  add_number_option(cmd, "--leg-strength", &o->leg_strength, "dysfunction-leg gear multiplier", 0.0,
                    1000.0);
  add_number_option(cmd, "--distance", &o->distance, "camera distance (0 = 3 x the robot's radius)",
                    0.0, 1e6);
  add_number_option(cmd, "--azimuth", &o->azimuth, "camera azimuth (degrees)", -1e6, 1e6);
  add_number_option(cmd, "--elevation", &o->elevation, "camera elevation (degrees)", -1e6, 1e6);
}

}  // namespace mixme::cli
