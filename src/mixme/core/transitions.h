#pragma once
// The transitions of evaluated episodes, for the gradient methods (PGA-ME's replay buffer,
// pga/replay_buffer.h). One row per control step that did not diverge: the global state
// (the robot's full observation) before the step, every agent's observation (agents in team
// order, concatenated), the joint action in [-1, 1] (tanh's output, actuator order), the team
// reward, the next state and observations, and the flags done (a terminal step) and
// truncated (the episode's last step at its length limit, not terminal). Steps after a
// termination do not exist (an episode ends at its terminal step).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mixme {

struct TransitionShape {
  std::size_t state = 0;   // floats of the global state
  std::size_t obs = 0;     // floats of all agents' observations together
  std::size_t action = 0;  // floats of the joint action
  // Floats of one stored row: state, obs, action, reward, next state, next obs, done, truncated.
  std::size_t row() const { return 2 * (state + obs) + action + 3; }
  // Offsets inside a row.
  std::size_t obs_at() const { return state; }
  std::size_t action_at() const { return state + obs; }
  std::size_t reward_at() const { return state + obs + action; }
  std::size_t next_state_at() const { return reward_at() + 1; }
  std::size_t next_obs_at() const { return next_state_at() + state; }
  std::size_t done_at() const { return next_obs_at() + obs; }
  std::size_t truncated_at() const { return done_at() + 1; }
  bool operator==(const TransitionShape&) const = default;
};

// Rows of one team's episodes, in step order (row-major, shape.row() floats each).
struct Transitions {
  TransitionShape shape;
  std::vector<float> rows;
  std::size_t size() const { return shape.row() == 0 ? 0 : rows.size() / shape.row(); }
  void clear() { rows.clear(); }
};

// One agent's part of a row: its observation (obs_size floats at obs_offset inside the row's
// obs block) and its entries of the joint action (indices into the action block).
struct TransitionAgent {
  std::size_t obs_offset = 0;
  std::size_t obs_size = 0;
  std::vector<std::size_t> actions;
};

// What a task's evaluator records (Task::transition_layout): the row shape and the agents in
// team order, their observations in order making up the obs block. No agents: the task's
// evaluator records no transitions.
struct TransitionLayout {
  TransitionShape shape;
  std::vector<TransitionAgent> agents;
  bool empty() const { return agents.empty(); }
};

}  // namespace mixme
