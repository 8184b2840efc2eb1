#pragma once
// TD3 (Fujimoto et al. 2018) for a team, as PGA-ME trains it (QDax's QualityPGEmitter) with
// a centralised critic (MATD3): twin Q heads over concat(global state, joint action), target
// networks, target policy smoothing and delayed greedy-actor updates. The greedy actor is a
// team of per-agent MLPs (tanh heads, the policies' own shapes); the joint action is every
// agent's output at its actuators' columns.
//
// One critic step on a minibatch of B transitions (s, o, a, r, s', o', done, trunc):
//   a' = clip(pi'(o') + clip(noise * N(0, 1), -noise_clip, noise_clip), -1, 1)
//   y  = r + (1 - done) * discount * min(Q1'(s', a'), Q2'(s', a'))
//   loss = sum over the heads of mean_b ((1 - trunc) (Q_k(s, a) - y))^2; Adam (critic_lr);
//   target critic <- tau * critic + (1 - tau) * target critic.
// Every policy_delay-th critic step also moves the greedy actor team by Adam (actor_lr) on
// -mean_b Q1(s, pi(o)) and soft-updates the target actor.
//
// Policy-gradient variation (policy_gradient): a team's chosen agents each take Adam steps
// (a fresh optimiser per agent, lr) on -mean_b Q1(s, pi_1(o_1), ..., pi_N(o_N)); agent i
// differentiates only its own MLP, the others act by their current parameters.
//
// Every minibatch and noise draw comes from a stream named by (seed, iteration, step), the
// arithmetic of one call is single-threaded with a fixed order: results are the same bits for
// any thread count. Not thread-safe: one Td3 per thread (copy_critic_from for workers).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/team.h"
#include "mixme/core/transitions.h"
#include "mixme/pga/replay_buffer.h"
#include "mixme/policy/adam.h"
#include "mixme/policy/mlp_grad.h"

namespace mixme {

struct Td3Config {
  std::size_t hidden = 256;  // width of both critic hidden layers
  double critic_lr = 3e-4;
  double actor_lr = 3e-4;
  double discount = 0.99;
  double tau = 0.005;
  double noise = 0.2;
  double noise_clip = 0.5;
  std::size_t policy_delay = 2;
  std::size_t batch = 256;
};

// One agent of the team: its MLP shape (input = its observation, output = its actions),
// where its observation starts in a transition's obs, and the joint-action columns it drives.
struct PgaAgent {
  MlpShape shape;
  std::size_t obs_offset = 0;
  std::vector<std::size_t> actuators;
};

class Td3 {
 public:
  // agents: in team order, their observations concatenated make shape.obs and their
  // actuators lie in [0, shape.action). Throws std::invalid_argument otherwise.
  Td3(std::vector<PgaAgent> agents, TransitionShape shape, Td3Config config);

  const TeamLayout& layout() const { return layout_; }
  const TransitionShape& shape() const { return shape_; }
  const Td3Config& config() const { return config_; }
  bool initialised() const { return initialised_; }
  std::uint64_t critic_steps() const { return steps_; }
  // The greedy actor team (layout() genes) and the critic's genes (head 1, then head 2).
  const std::vector<Gene>& actor() const { return actor_; }
  const std::vector<Gene>& critic() const { return critic_; }

  // Greedy actor (and its target) <- team; critic heads lecun-uniform from
  // Rng::stream(seed, kCritic, 2^64 - 1, 0), targets copies.
  void initialise(const Gene* team, std::uint64_t seed);
  // `steps` critic steps on buffer (non-empty); step j draws from Rng::stream(seed, kCritic,
  // iteration, j). Needs initialise().
  void train(const ReplayBuffer& buffer, std::uint64_t seed, std::uint64_t iteration,
             std::size_t steps);
  // child <- parent moved by `steps` Adam steps (learning_rate) of the agents with
  // vary[i] != 0; step s uses the minibatch rows batches[s * batch .. (s + 1) * batch).
  void policy_gradient(const ReplayBuffer& buffer, const std::vector<std::size_t>& batches,
                       std::size_t batch, std::size_t steps, double learning_rate,
                       const std::vector<std::uint8_t>& vary, const Gene* parent, Gene* child);
  // mean over rows of Q1(s, pi(o)) for the team's policies (the policy-gradient objective).
  double mean_q1(const ReplayBuffer& buffer, const std::vector<std::size_t>& rows,
                 const Gene* team);
  // Q1 and Q2 of the current critic at given (state, action) rows: input n x
  // (state + action) floats, out n x 2.
  void q_values(const float* input, std::size_t n, float* out);

  // critic() <- other's (same shapes): a worker copy for policy_gradient on another thread.
  void copy_critic_from(const Td3& other) { critic_ = other.critic_; }

  // Bytes of everything (networks, targets, optimisers, step counter); load needs the same
  // agents, shape and config (InputError otherwise).
  void save(std::string* out) const;
  void load(const std::string& in, std::size_t* pos);
  bool operator==(const Td3& other) const;

 private:
  // Gathers rows into the minibatch buffers (n rows).
  void gather(const ReplayBuffer& buffer, const std::size_t* rows, std::size_t n);
  // The team's joint action on obs (n rows of shape_.obs) into joint (n x action); keeps each
  // agent's activations for backward.
  void act(const Gene* team, const float* obs, std::size_t n, float* joint);
  // Writes concat(state, joint) rows into input_.
  void critic_input(const float* state, const float* joint, std::size_t n);
  // d(-mean Q1)/d(joint action) at input_ (n rows) into grad_joint_ (n x action).
  void q1_action_gradient(const Gene* critic, std::size_t n);
  // Agent i's columns of grad_joint_ (n rows) back through its network (the activations of
  // the last act()) into its part of grad_team_, which it returns.
  Gene* agent_backward(std::size_t i, std::size_t n);

  std::vector<PgaAgent> agents_;
  TransitionShape shape_;
  Td3Config config_;
  TeamLayout layout_;
  MlpShape head_shape_;
  std::size_t head_genes_ = 0;
  bool initialised_ = false;
  std::uint64_t steps_ = 0;
  std::vector<Gene> critic_, target_critic_, actor_, target_actor_;
  Adam critic_adam_, actor_adam_;
  // Scratch.
  std::vector<MlpGrad> agent_nets_;
  std::vector<MlpGrad> heads_;
  std::vector<float> s_, o_, a_, r_, s2_, o2_, d_, t_;
  std::vector<std::vector<float>> agent_obs_, agent_out_, agent_grad_;
  std::vector<float> joint_, input_, q1_, q2_, y_, grad_q_, grad_input_, grad_joint_;
  std::vector<Gene> grad_critic_, grad_team_;
};

}  // namespace mixme
