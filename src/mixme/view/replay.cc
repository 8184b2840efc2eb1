#include "mixme/view/replay.h"

#include <mujoco/mujoco.h>

#include <memory>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/experiment/experiment.h"
#include "mixme/particles/particle_task.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/episode_runner.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

void agent_colour(int agent, float rgb[3]) {
  static const unsigned kTab10[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                      0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  const unsigned c = kTab10[static_cast<unsigned>(agent) % 10];
  rgb[0] = static_cast<float>((c >> 16) & 0xff) / 255.0f;
  rgb[1] = static_cast<float>((c >> 8) & 0xff) / 255.0f;
  rgb[2] = static_cast<float>(c & 0xff) / 255.0f;
}

ReplayModel describe_model(const Robot& robot, const std::vector<AgentView>& views) {
  const mjModel* m = robot.model();
  ReplayModel out;
  out.robot = robot.name();
  out.dt = robot.dt();
  out.body_agent.assign(m->nbody, -1);
  for (int b = 0; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    out.body_names.push_back(name ? name : "body" + std::to_string(b));
  }
  for (std::size_t a = 0; a < views.size(); ++a) {
    out.agent_names.push_back(views[a].name);
    for (const int act : views[a].actuators) {
      if (m->actuator_trntype[act] != mjTRN_JOINT) continue;
      const int joint = m->actuator_trnid[2 * act];
      out.body_agent[m->jnt_bodyid[joint]] = static_cast<int>(a);
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    ReplayGeom geom;
    geom.type = m->geom_type[g];
    geom.body = m->geom_bodyid[g];
    for (int k = 0; k < 3; ++k) geom.size[k] = m->geom_size[3 * g + k];
    for (int k = 0; k < 3; ++k) geom.pos[k] = m->geom_pos[3 * g + k];
    for (int k = 0; k < 4; ++k) geom.quat[k] = m->geom_quat[4 * g + k];
    for (int k = 0; k < 4; ++k) geom.rgba[k] = m->geom_rgba[4 * g + k];
    const int agent = out.body_agent[geom.body];
    if (agent >= 0) agent_colour(agent, geom.rgba);
    out.geoms.push_back(geom);
  }
  return out;
}

namespace {

// A replay of cell's elite with the archive's record of it, its frames reserved for `steps`
// control steps of num_bodies bodies.
Replay start_replay(const Checkpoint& ckpt, CellIndex cell, std::uint64_t episode, int num_bodies,
                    int steps) {
  const std::size_t dim = ckpt.descriptor_dim;
  Replay r;
  r.cell = cell;
  r.episode = episode;
  r.seed = ckpt.seed;
  r.archived_fitness = ckpt.fitness[cell];
  r.archived_descriptor.assign(ckpt.descriptors.begin() + cell * dim,
                               ckpt.descriptors.begin() + (cell + 1) * dim);
  r.num_bodies = num_bodies;
  r.frames.reserve(static_cast<std::size_t>(steps + 1) * num_bodies * 7);
  return r;
}

// The particle world drawn as the page draws a robot: a floor, one sphere body per agent (its
// colour, radius 0.15) and one per landmark (grey, radius 0.05), in the plane z = 0.
ReplayModel describe_particles(const ParticleTaskOptions& o) {
  ReplayModel out;
  out.robot = o.task;
  out.dt = SpreadConstants::kDt;
  const int n = static_cast<int>(o.agents);
  out.body_names.push_back("world");
  out.body_agent.push_back(-1);
  ReplayGeom floor;
  floor.type = mjGEOM_PLANE;
  floor.size[0] = floor.size[1] = 3.0;
  floor.size[2] = 0.05;
  floor.pos[2] = -SpreadConstants::kAgentSize;
  out.geoms.push_back(floor);
  for (int i = 0; i < 2 * n; ++i) {
    const bool agent = i < n;
    out.body_names.push_back(agent ? "agent_" + std::to_string(i)
                                   : "landmark_" + std::to_string(i - n));
    out.body_agent.push_back(agent ? i : -1);
    if (agent) out.agent_names.push_back("agent_" + std::to_string(i));
    ReplayGeom g;
    g.type = mjGEOM_SPHERE;
    g.body = i + 1;
    g.size[0] = agent ? SpreadConstants::kAgentSize : SpreadConstants::kLandmarkSize;
    if (agent) {
      agent_colour(i, g.rgba);
    } else {
      g.rgba[0] = g.rgba[1] = g.rgba[2] = 0.25f;
    }
    out.geoms.push_back(g);
  }
  if (o.descriptor == SpreadDescriptor::kLandmarkDistance) {
    for (const std::string& a : out.agent_names)
      out.descriptor_names.push_back(a + " landmark distance");
  } else {
    out.descriptor_names = {"mean pairwise distance", "agents colliding per step"};
  }
  return out;
}

// Particle runs: the episode ParticleTask::evaluate_episodes plays for (cell, episode), every
// agent and landmark recorded as a body at (x, y, 0) with the identity orientation.
Replays record_particle_replays(const ParticleTask& task, const Checkpoint& ckpt,
                                const TeamBatch& teams, const std::vector<CellIndex>& cells,
                                std::uint64_t episode, int length) {
  ParticleTaskOptions options = task.options();
  if (length > 0) options.episode_length = length;
  Replays out;
  out.model = describe_particles(options);
  SpreadEpisodeRunner runner(options);
  const SpreadWorld& world = runner.world();
  const std::size_t n = options.agents;
  for (std::size_t t = 0; t < cells.size(); ++t) {
    Replay r =
        start_replay(ckpt, cells[t], episode, static_cast<int>(2 * n + 1), options.episode_length);
    auto record = [&] {
      const double origin[7] = {0, 0, 0, 1, 0, 0, 0};
      r.frames.insert(r.frames.end(), origin, origin + 7);
      for (const std::vector<double>* xy : {&world.agent_pos(), &world.landmark_pos()}) {
        for (std::size_t i = 0; i < n; ++i) {
          const double body[7] = {(*xy)[2 * i], (*xy)[2 * i + 1], 0, 1, 0, 0, 0};
          r.frames.insert(r.frames.end(), body, body + 7);
        }
      }
    };
    runner.set_team(teams.team(t));
    Rng rng =
        Rng::stream(ckpt.seed, Purpose::kEvaluation, static_cast<std::uint64_t>(cells[t]), episode);
    r.descriptor.assign(ckpt.descriptor_dim, 0.0);
    double terms[2];
    r.total_reward = runner.play(rng, r.descriptor.data(), terms, record);
    r.steps = options.episode_length;
    out.replays.push_back(std::move(r));
  }
  return out;
}

}  // namespace

Replays record_replays(const StoredRun& run, const std::vector<CellIndex>& cells,
                       std::uint64_t episode, int length) {
  ExperimentConfig cfg = run.config;
  if (!cfg.is_robot()) {
    throw InputError("run '" + run.dir + "' optimised the benchmark task '" + cfg.task +
                     "'; only robot runs have replays (env: " + join_choices(robot_names()) + ")");
  }
  const Checkpoint& ckpt = run.checkpoint;
  const TeamBatch teams = stored_teams(ckpt, cells);  // checks each cell holds an elite
  cfg.threads = 1;                                    // episodes one by one: no thread pool
  // The task `mixme eval` builds (reevaluate.cc's evaluate_elites: make_task of the config).
  std::unique_ptr<Task> task = make_task(cfg);
  if (!(task->spec().layout == teams.layout())) {
    throw InputError("run " + run.dir + ": the stored teams do not fit " + cfg.target() +
                     " as this build defines it (agent parameter counts differ)");
  }
  if (const auto* particles = dynamic_cast<const ParticleTask*>(task.get())) {
    return record_particle_replays(*particles, ckpt, teams, cells, episode, length);
  }
  auto* robot_task = dynamic_cast<RobotTask*>(task.get());
  if (robot_task == nullptr) throw InputError("run '" + run.dir + "' is not a robot task");
  const Robot& robot = robot_task->robot();
  Replays out;
  out.model = describe_model(robot, robot_task->views());
  out.model.descriptor_names = robot_task->descriptor().names;
  const int steps_max =
      length > 0 ? length : static_cast<int>(robot_task->options().episode_length);
  TeamPolicy policy(robot.model(), robot_task->views(), robot_task->options().hidden);
  EpisodeRunner runner(robot, robot_task->descriptor());
  policy.bind(runner.data());
  std::vector<double> action(robot.num_actuators(), 0.0);
  const int nbody = robot.model()->nbody;

  for (std::size_t t = 0; t < cells.size(); ++t) {
    Replay r = start_replay(ckpt, cells[t], episode, nbody, steps_max);
    const mjData* d = runner.data();
    auto record = [&] {
      for (int b = 0; b < nbody; ++b) {
        r.frames.insert(r.frames.end(), d->xpos + 3 * b, d->xpos + 3 * b + 3);
        r.frames.insert(r.frames.end(), d->xquat + 4 * b, d->xquat + 4 * b + 4);
      }
    };
    policy.set_team(teams.team(t));
    Rng rng =
        Rng::stream(ckpt.seed, Purpose::kEvaluation, static_cast<std::uint64_t>(cells[t]), episode);
    runner.reset(rng);
    record();
    const EpisodeOutcome outcome =
        run_episode(runner, policy, action.data(), steps_max, [&](const StepResult&) { record(); });
    r.total_reward = outcome.fitness;
    r.steps = outcome.length;
    r.terminated = outcome.terminated;
    r.diverged = outcome.diverged;
    r.descriptor.assign(robot_task->descriptor().dim(), 0.0);
    runner.write_descriptor(r.descriptor.data());
    out.replays.push_back(std::move(r));
  }
  return out;
}

}  // namespace mixme
