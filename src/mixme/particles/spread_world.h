#pragma once
// The cooperative particle world's simple_spread: N agents (radius 0.15, colliding) must cover
// N landmarks (radius 0.05, not colliding) in a 2-D world with damping and soft contacts.
//
// Pinned reference: PettingZoo's MPE (pettingzoo/mpe/_mpe_utils/core.py, simple_env.py,
// pettingzoo/mpe/simple_spread/simple_spread.py). Its World.step integrates as
//   v <- v * (1 - damping);  v <- v + F / m * dt;  p <- p + v * dt
// (MPE2 and JaxMARL move p first; they are not what this code follows). One step, in order:
//   1. each agent's force u_i from its action (continuous: u = 5 [a1 - a2, a3 - a4] with the
//      action a in [0, 1]^5, indices from 0; discrete: 0 none, 1 -x, 2 +x, 3 -y, 4 +y, times 5);
//   2. soft contact between every pair of agents a < b (landmarks do not collide):
//      pen = k * logaddexp(0, -(d - (r_a + r_b)) / k), k = contact_margin;
//      f = contact_force * (p_a - p_b) / d * pen, added to a and subtracted from b;
//   3. the integration above, for every agent (landmarks never move);
//   4. rewards of the new state: global = -sum over landmarks of the distance to the nearest
//      agent; local_i = -(the number of other agents j with |p_i - p_j| < r_i + r_j);
//      reward_i = global * (1 - local_ratio) + local_i * local_ratio.
// Nothing inside a step is random. Every operation is the reference's, in its order, in double
// precision, so a trajectory matches the reference to rounding (tests/particles).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/rng.h"

namespace mixme {

// World and scenario constants of the reference.
struct SpreadConstants {
  static constexpr double kDt = 0.1;
  static constexpr double kDamping = 0.25;
  static constexpr double kMass = 1.0;
  static constexpr double kContactForce = 100.0;
  static constexpr double kContactMargin = 1e-3;
  static constexpr double kAgentSize = 0.15;
  static constexpr double kLandmarkSize = 0.05;
  static constexpr double kSensitivity = 5.0;       // simple_env.py: u *= 5 (agent.accel is None)
  static constexpr int kDefaultEpisodeLength = 25;  // max_cycles
  static constexpr double kDefaultLocalRatio = 0.5;
  static constexpr std::size_t kActionSize = 5;  // outputs of each agent's policy
  static constexpr std::size_t kCommDim = 2;     // world.dim_c; silent agents send zeros
};

inline constexpr std::size_t kMinSpreadAgents = 2;
inline constexpr std::size_t kMaxSpreadAgents = 48;

enum class SpreadActions { kContinuous, kDiscrete };
std::vector<std::string> spread_actions_names();  // "continuous", "discrete"
const char* spread_actions_name(SpreadActions value);
// Throws InputError naming the key `particles.actions` and the valid choices.
SpreadActions parse_spread_actions(const std::string& name);

// Observation size of one agent: velocity 2, position 2, landmarks 2N, other agents 2(N-1),
// their communication 2(N-1) (zeros). 18 for N = 3.
constexpr std::size_t spread_observation_size(std::size_t n) { return 4 + 2 * n + 4 * (n - 1); }

// The force of one agent's action (before contacts), the reference's _set_action:
// continuous: a[0..4] clipped to [0, 1] (PettingZoo's ClipOutOfBoundsWrapper), then
// u = [a1 - a2, a3 - a4] * 5; discrete: the argmax of a[0..4] (first on ties) as the action
// index. a: 5 values.
void spread_action_force(SpreadActions actions, const double* a, double u[2]);
// The discrete action index as the reference takes it: 0 none, 1 -x, 2 +x, 3 -y, 4 +y.
void spread_discrete_force(int action, double u[2]);
// The first index of the largest of a[0..4].
int spread_argmax(const double* a);

// numpy.logaddexp(0, x), the same branches.
double logaddexp0(double x);

// Per-step quantities of the rewards, after a step.
struct SpreadRewards {
  double global = 0.0;              // -sum_l min_i |p_i - l|
  std::vector<double> local;        // [N] -collisions of agent i
  std::vector<double> agent;        // [N] reward_i
  double team = 0.0;                // sum_i reward_i (in agent order)
  std::size_t colliding_pairs = 0;  // pairs i < j with |p_i - p_j| < 2 r
};

class SpreadWorld {
 public:
  // n in [kMinSpreadAgents, kMaxSpreadAgents], local_ratio in [0, 1]; else InputError naming
  // `agents` or `particles.local_ratio`.
  SpreadWorld(std::size_t n, double local_ratio);

  std::size_t num_agents() const { return n_; }
  double local_ratio() const { return local_ratio_; }
  std::size_t observation_size() const { return spread_observation_size(n_); }

  // The reference's reset_world: for each agent in order p = (U(-1, 1), U(-1, 1)), v = 0;
  // then for each landmark in order l = (U(-1, 1), U(-1, 1)). Draws from rng.uniform(-1, 1).
  // rewards() then describes the initial state.
  void reset(Rng& rng);
  // Sets the state directly ([N x 2] each, row-major; landmarks never move); rewards() then
  // describes it.
  void set_state(const double* agent_pos, const double* agent_vel, const double* landmark_pos);

  // One world step with the agents' forces u ([N x 2], from spread_action_force); the rewards
  // of the new state are in rewards().
  void step(const double* u);
  // step() from the agents' raw actions ([N x 5]).
  void step_actions(SpreadActions actions, const double* a);

  // Agent i's observation of the current state (observation_size() values); the float
  // version is the double one rounded (what the policy reads).
  void observe(std::size_t i, double* out) const;
  void observe(std::size_t i, float* out) const;
  // observe() without the trailing 2(N - 1) communication zeros (left as they are in out): for
  // a buffer that holds them already.
  void observe_moving_part(std::size_t i, float* out) const;
  const SpreadRewards& rewards() const { return rewards_; }
  // The rewards of the current state (what step() leaves in rewards()).
  void compute_rewards();

  const std::vector<double>& agent_pos() const { return pos_; }
  const std::vector<double>& agent_vel() const { return vel_; }
  const std::vector<double>& landmark_pos() const { return landmarks_; }
  // Distance of agent i to its nearest landmark, in the state rewards() describes (after
  // step() or compute_rewards()).
  double nearest_landmark_distance(std::size_t i) const;

 private:
  std::size_t n_;
  double local_ratio_;
  std::vector<double> pos_, vel_, landmarks_;  // [N x 2] each
  std::vector<double> force_;                  // [N x 2], scratch
  std::vector<double> u_;                      // [N x 2], scratch for step_actions
  std::vector<double> nearest_;                // [N] nearest landmark distance per agent
  SpreadRewards rewards_;

  template <typename T>
  void observe_as(std::size_t i, T* out, bool communication) const;
};

}  // namespace mixme
