#pragma once
// PGA-ME's learned state for one run (the GradientLearner of variation/gradient_learner.h):
// the replay buffer, the TD3 critic and the greedy actor team, and the policy-gradient
// offspring made from them.
//
// learn(batch of iteration t): every team's transitions enter the buffer in batch order; at
// t = 0 the greedy actor becomes team 0 of the initial batch (QDax: the first genotype) and
// the critic is initialised; then td3.critic_steps critic steps (Td3::train, streams of t).
// vary(slots of iteration t): the first pg slot is the greedy actor team; every other child
// is its parent after pg.steps Adam steps (Td3::policy_gradient) of pg.agents agents (0 or
// >= the team's agents: all; else a subset drawn uniformly from the slot's own stream
// kPolicyGradient), step s on pg.batch rows drawn from Rng::stream(seed, kPgaBatch, t, s),
// the same rows for every child of the batch.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mixme/core/transitions.h"
#include "mixme/pga/replay_buffer.h"
#include "mixme/pga/td3.h"
#include "mixme/variation/gradient_learner.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

// The agents of a task's transitions (Task::transition_layout): MLP shapes with `hidden`, one
// per agent, each reading its observation and writing its actions.
std::vector<PgaAgent> pga_agents(const TransitionLayout& layout,
                                 const std::vector<std::size_t>& hidden);
// Bytes a learner of these settings may hold: the full replay buffer, the networks and their
// optimisers (the memory estimate's "gradients" entry).
std::uint64_t pga_learner_bytes(const TransitionShape& shape, const std::vector<PgaAgent>& agents,
                                const VariationParams& params);

class PgaLearner : public GradientLearner {
 public:
  // threads: how many threads make the policy-gradient offspring (0 = every hardware thread;
  // offspring k of a call goes to thread (k - 1) % threads, each child computed alone, so the
  // results are the same bits for any count). The critic trains on the calling thread.
  PgaLearner(std::vector<PgaAgent> agents, TransitionShape shape, const VariationParams& params,
             int threads = 1);

  void learn(const TeamBatch& batch, const Evaluations& evals, std::uint64_t seed,
             std::uint64_t iteration) override;
  void vary(const OperatorCall& call, std::uint64_t seed, std::uint64_t iteration) override;
  std::string save() const override;
  void load(const std::string& bytes) override;

  const ReplayBuffer& buffer() const { return buffer_; }
  Td3& td3() { return td3_; }
  const Td3& td3() const { return td3_; }

 private:
  VariationParams params_;
  ReplayBuffer buffer_;
  Td3 td3_;
  std::vector<std::size_t> batches_;
  std::vector<PgaAgent> agents_;
  TransitionShape shape_;
  std::size_t threads_ = 1;
  std::vector<std::unique_ptr<Td3>> workers_;  // threads_ - 1 critics for vary(), made on use
};

}  // namespace mixme
