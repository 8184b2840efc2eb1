#pragma once
// The seam between the MAP-Elites loop and a gradient method's learned state (PGA-ME: a
// replay buffer, a TD3 critic and a greedy actor team; pga/pga_learner.h implements it). The
// loop feeds it every evaluated batch (learn), the policy-gradient operator of the operator
// table asks it for offspring (vary), and the checkpoint stores its bytes (save / load), so a
// resumed run continues bit for bit. Only the variation library's types appear here, so the
// operator table does not depend on how the gradients are computed.

#include <cstdint>
#include <string>

#include "mixme/core/evaluator.h"
#include "mixme/core/team.h"

namespace mixme {

struct OperatorCall;

class GradientLearner {
 public:
  virtual ~GradientLearner() = default;
  // After the batch of `iteration` (0: the initial teams) was evaluated with
  // evals.record_transitions: stores its transitions and trains. Throws InputError if evals
  // carry no transitions (evaluations from outside the task's own evaluator).
  virtual void learn(const TeamBatch& batch, const Evaluations& evals, std::uint64_t seed,
                     std::uint64_t iteration) = 0;
  // The policy-gradient operator's offspring of iteration `iteration` (call.count consecutive
  // slots, their parents and streams as for any operator).
  virtual void vary(const OperatorCall& call, std::uint64_t seed, std::uint64_t iteration) = 0;
  // The whole state as bytes (for the checkpoint), and back. load throws InputError for bytes
  // of another shape or a damaged state.
  virtual std::string save() const = 0;
  virtual void load(const std::string& bytes) = 0;
};

}  // namespace mixme
