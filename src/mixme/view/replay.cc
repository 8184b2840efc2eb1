#include "mixme/view/replay.h"

#include <mujoco/mujoco.h>

#include <memory>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/experiment/experiment.h"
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

Replays record_replays(const StoredRun& run, const std::vector<CellIndex>& cells,
                       std::uint64_t episode, int length) {
  ExperimentConfig cfg = run.config;
  if (!cfg.is_robot()) {
    throw InputError("run '" + run.dir + "' optimised the benchmark task '" + cfg.task +
                     "'; only robot runs have replays (env: " + join_choices(robot_names()) +
                     ")");
  }
  const Checkpoint& ckpt = run.checkpoint;
  const TeamBatch teams = stored_teams(ckpt, cells);  // checks each cell holds an elite
  cfg.threads = 1;  // episodes one by one: no thread pool
  // The task `mixme eval` builds (reevaluate.cc's evaluate_elites: make_task of the config).
  std::unique_ptr<Task> task = make_task(cfg);
  auto* robot_task = dynamic_cast<RobotTask*>(task.get());
  if (robot_task == nullptr) throw InputError("run '" + run.dir + "' is not a robot task");
  if (!(task->spec().layout == teams.layout())) {
    throw InputError("run " + run.dir + ": the stored teams do not fit " + cfg.target() +
                     " as this build defines it (agent parameter counts differ)");
  }
  const Robot& robot = robot_task->robot();
  Replays out;
  out.model = describe_model(robot, robot_task->views());
  out.model.descriptor_names = robot_task->descriptor().names;
  const int steps_max = length > 0 ? length : static_cast<int>(robot_task->options().episode_length);
  TeamPolicy policy(robot.model(), robot_task->views(), robot_task->options().hidden);
  EpisodeRunner runner(robot, robot_task->descriptor());
  policy.bind(runner.data());
  std::vector<double> action(robot.num_actuators(), 0.0);
  const int nbody = robot.model()->nbody;
  const std::size_t dim = ckpt.descriptor_dim;

  for (std::size_t t = 0; t < cells.size(); ++t) {
    Replay r;
    r.cell = cells[t];
    r.episode = episode;
    r.seed = ckpt.seed;
    r.archived_fitness = ckpt.fitness[cells[t]];
    r.archived_descriptor.assign(ckpt.descriptors.begin() + cells[t] * dim,
                                 ckpt.descriptors.begin() + (cells[t] + 1) * dim);
    r.num_bodies = nbody;
    r.frames.reserve(static_cast<std::size_t>(steps_max + 1) * nbody * 7);
    const mjData* d = runner.data();
    auto record = [&] {
      for (int b = 0; b < nbody; ++b) {
        r.frames.insert(r.frames.end(), d->xpos + 3 * b, d->xpos + 3 * b + 3);
        r.frames.insert(r.frames.end(), d->xquat + 4 * b, d->xquat + 4 * b + 4);
      }
    };
    policy.set_team(teams.team(t));
    Rng rng = Rng::stream(ckpt.seed, Purpose::kEvaluation, static_cast<std::uint64_t>(cells[t]),
                          episode);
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
