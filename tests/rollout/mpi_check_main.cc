// Run by mpirun (see extra.cmake, 2 and 8 ranks). Checks that MpiEvaluator over all ranks gives
// bitwise the results of one process, for uneven, tiny and empty batches (fewer teams than
// ranks included), on the fixture and a real robot, with and without transitions.
// With --fail-on-rank R, rank R's evaluator throws: the job must abort with the message.
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixture_robot.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"
#include "mixme/rollout/mpi_evaluator.h"
#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/robot_task.h"

namespace {

using namespace mixme;

class ThrowingEvaluator : public Evaluator {
 public:
  void evaluate(const TeamBatch&, const EvaluationKey&, Evaluations*) override {
    throw std::runtime_error("deliberate failure in the evaluator");
  }
};

bool same(const Evaluations& a, const Evaluations& b, const std::string& what) {
  const bool ok = a.fitness == b.fitness && a.descriptors == b.descriptors &&
                  a.length == b.length && a.terms == b.terms && a.term_names == b.term_names &&
                  a.env_steps == b.env_steps && a.descriptor_dim == b.descriptor_dim;
  // Compare bits, not values: NaN fitness must match too.
  bool bits = a.fitness.size() == b.fitness.size();
  for (std::size_t i = 0; bits && i < a.fitness.size(); ++i) {
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bits, NaN included
    bits = std::memcmp(&a.fitness[i], &b.fitness[i], sizeof(double)) == 0;
  }
  std::printf("%-40s %zu teams, %llu steps: %s\n", what.c_str(), a.size(),
              static_cast<unsigned long long>(a.env_steps), ok && bits ? "identical" : "DIFFERENT");
  return ok && bits;
}

TeamBatch fixture_teams(const std::vector<AgentView>& views, std::size_t n,
                        const std::vector<std::size_t>& hidden) {
  TeamBatch teams(team_policy_layout(views, hidden), n);
  for (std::size_t b = 0; b < n; ++b) {
    Rng rng = Rng::stream(21, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      lecun_uniform_init(agent_mlp_shape(views[i], hidden), rng, teams.agent(b, i));
    }
    for (std::size_t g = 0; g < teams.layout().total(); ++g) teams.team(b)[g] *= 3.0f;
  }
  return teams;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  int fail_rank = -1;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--fail-on-rank") fail_rank = std::stoi(argv[i + 1]);
  }
  const std::vector<std::size_t> hidden = {16, 16};
  auto robot = testing::make_fixture({0.3, 30.0});
  const auto views = agent_views(*robot, false, "");
  RolloutEvaluator fixture_local(robot, views, RolloutOptions{200, hidden, 2, 1});
  RobotTaskOptions hopper_options;
  hopper_options.robot = "hopper";
  hopper_options.threads = 1;
  RobotTask hopper(hopper_options);

  if (fail_rank >= 0) {
    ThrowingEvaluator throwing;
    Evaluator& local = session.rank() == fail_rank ? static_cast<Evaluator&>(throwing)
                                                   : static_cast<Evaluator&>(fixture_local);
    if (session.rank() != 0) {
      mpi_worker_loop(local);
      return 0;
    }
    MpiEvaluator mpi(local);
    Evaluations out;
    mpi.evaluate(fixture_teams(views, 7, hidden), {1, 2, 3}, &out);
    std::printf("no rank failed\n");
    return 1;
  }

  // Two tasks in one job: the fixture first, then hopper, each with its own worker loop.
  if (session.rank() != 0) {
    mpi_worker_loop(fixture_local);
    mpi_worker_loop(hopper.evaluator());
    return 0;
  }
  std::printf("ranks: %d\n", session.size());
  bool ok = session.size() >= 2;
  {
    MpiEvaluator mpi(fixture_local);
    for (std::size_t n : {7u, 1u, 0u, 5u, 40u}) {
      const TeamBatch teams = fixture_teams(views, n, hidden);
      const EvaluationKey key{77, 4, 1000};
      Evaluations distributed, single;
      mpi.evaluate(teams, key, &distributed);
      fixture_local.evaluate(teams, key, &single);
      ok &= same(distributed, single, "fixture, batch of " + std::to_string(n));
    }
  }
  {
    MpiEvaluator mpi(hopper.evaluator());
    for (std::size_t n : {7u, 61u}) {
      TeamBatch teams(hopper.spec().layout, n);
      hopper.initialise(&teams, 3);
      Evaluations distributed, single;
      mpi.evaluate(teams, {5, 9, 70}, &distributed);
      hopper.evaluator().evaluate(teams, {5, 9, 70}, &single);
      ok &= same(distributed, single, "hopper, batch of " + std::to_string(n));
    }
    // With transitions (the gradient methods): every team's rows come back to rank 0, the
    // bits and order of one process's.
    for (std::size_t n : {7u, 61u}) {
      TeamBatch teams(hopper.spec().layout, n);
      hopper.initialise(&teams, 4);
      Evaluations distributed, single;
      distributed.record_transitions = single.record_transitions = true;
      mpi.evaluate(teams, {6, 2, 30}, &distributed);
      hopper.evaluator().evaluate(teams, {6, 2, 30}, &single);
      bool rows = distributed.record_transitions && distributed.transitions.size() == n &&
                  single.transitions.size() == n;
      std::size_t count = 0;
      for (std::size_t b = 0; rows && b < n; ++b) {
        const Transitions &d = distributed.transitions[b], &s = single.transitions[b];
        rows = d.shape == s.shape && d.rows.size() == s.rows.size() && s.size() > 0 &&
               std::memcmp(d.rows.data(), s.rows.data(), s.rows.size() * sizeof(float)) == 0;
        count += s.size();
      }
      std::printf("%-40s %zu transitions: %s\n",
                  ("hopper transitions, batch of " + std::to_string(n)).c_str(), count,
                  rows ? "identical" : "DIFFERENT");
      ok &= rows && same(distributed, single, "hopper recording, batch of " + std::to_string(n));
    }
  }
  std::printf("%s\n", ok ? "MPI CHECK PASSED" : "MPI CHECK FAILED");
  return ok ? 0 : 1;
}
