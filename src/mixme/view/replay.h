#pragma once
// Replays of archived elites for the archive explorer (mixme view): an elite's episode played
// by the engine's episode runner (rollout/episode_runner.h) from the initial state `mixme eval
// --cell C` uses for that episode (Rng::stream(run seed, kEvaluation, C, episode)), recorded
// as every body's world position and orientation per frame (the initial state, then the state
// after each control step), plus the model's geoms, each coloured by the agent that drives its
// body. A particle-world run (simple_spread) is drawn the same way: one sphere body per agent
// and per landmark in the plane z = 0, above a floor.

#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/types.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/robots/observation.h"
#include "mixme/robots/robot.h"

namespace mixme {

// One geom of the model, in its body's frame (MuJoCo's compiled geom_* fields).
struct ReplayGeom {
  int type = 0;  // mjtGeom: 0 plane, 2 sphere, 3 capsule, 4 ellipsoid, 5 cylinder, 6 box, 7 mesh
  int body = 0;  // body id (0 = the world)
  double size[3] = {0, 0, 0};
  double pos[3] = {0, 0, 0};
  double quat[4] = {1, 0, 0, 0};  // w x y z
  float rgba[4] = {1, 1, 1, 1};   // the agent's colour for an agent's body, else the model's
};

// What the page draws of a robot: its geoms, and which agent drives each body.
struct ReplayModel {
  std::string robot;
  double dt = 0.0;                      // seconds per control step (one frame)
  std::vector<std::string> body_names;  // [nbody], body 0 = world
  std::vector<int>
      body_agent;  // [nbody]: the agent whose actuator moves a joint of the body, -1 if none
  std::vector<std::string> agent_names;
  std::vector<ReplayGeom> geoms;
  std::vector<std::string> descriptor_names;  // the task's descriptor entries (feet, or x, y)
};

// The colour of agent a (tab10, the colour order of matplotlib and `mixme plot`), RGB in [0, 1].
void agent_colour(int agent, float rgb[3]);

// body_agent from the views' actuators: an actuator with a joint transmission drives its
// joint's body. Geoms of a body with an agent take that agent's colour (alpha of the model).
ReplayModel describe_model(const Robot& robot, const std::vector<AgentView>& views);

struct Replay {
  CellIndex cell = -1;
  std::uint64_t episode = 0;
  std::uint64_t seed = 0;  // of the initial state's stream (the run's seed)
  double archived_fitness = 0.0;
  std::vector<double> archived_descriptor;
  // The episode as the engine scored it.
  double total_reward = 0.0;  // NaN if it diverged
  int steps = 0;
  bool terminated = false;
  bool diverged = false;
  std::vector<double> descriptor;
  // [frames x nbody x 7]: xpos (3) then xquat (w x y z) of every body, frames = steps + 1.
  std::vector<double> frames;
  int num_bodies = 0;
  int num_frames() const {
    return num_bodies ? static_cast<int>(frames.size() / (7 * num_bodies)) : 0;
  }
};

struct Replays {
  ReplayModel model;
  std::vector<Replay> replays;  // in the order of the cells asked for
};

// The episode `episode` of each cell's elite (cells must hold elites), `length` control steps
// at most (0 = the run's episode_length). Throws InputError for a benchmark run, an empty
// cell, or stored teams that do not fit the config's task.
Replays record_replays(const StoredRun& run, const std::vector<CellIndex>& cells,
                       std::uint64_t episode = 0, int length = 0);

}  // namespace mixme
