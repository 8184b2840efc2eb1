#include "mixme/variation/policy_gradient.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"
#include "mixme/variation/gradient_learner.h"

namespace mixme {
namespace {

void make(const OperatorCall& call) {
  if (call.learner == nullptr) {
    throw std::logic_error("policy-gradient operator called without a gradient learner");
  }
  call.learner->vary(call, call.seed, call.iteration);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr OperatorParam kParams[] = {
    {"pg.steps", "policy gradient: Adam steps per offspring (whole number)",
     &VariationParams::pg_steps, 0.0, 1e6},
    {"pg.learning_rate", "policy gradient: Adam learning rate", &VariationParams::pg_learning_rate,
     0.0, kInf, true},
    {"pg.batch", "policy gradient: transitions per step, shared by the batch (whole number)",
     &VariationParams::pg_batch, 1.0, 1e6},
    {"pg.agents", "policy gradient: agents varied per offspring, a random subset; 0 = all",
     &VariationParams::pg_agents, 0.0, 1e6},
    {"td3.critic_steps", "TD3: critic steps per iteration (whole number)",
     &VariationParams::td3_critic_steps, 0.0, 1e7},
    {"td3.batch", "TD3: transitions per critic step (whole number)", &VariationParams::td3_batch,
     1.0, 1e6},
    {"td3.hidden", "TD3: width of the critic's two hidden layers (whole number)",
     &VariationParams::td3_hidden, 1.0, 65536.0},
    {"td3.critic_lr", "TD3: critic Adam learning rate", &VariationParams::td3_critic_lr, 0.0, kInf,
     true},
    {"td3.actor_lr", "TD3: greedy actor team's Adam learning rate", &VariationParams::td3_actor_lr,
     0.0, kInf, true},
    {"td3.discount", "TD3: discount", &VariationParams::td3_discount, 0.0, 1.0},
    {"td3.tau", "TD3: soft update rate of the target networks", &VariationParams::td3_tau, 0.0,
     1.0},
    {"td3.noise", "TD3: target policy smoothing noise (standard deviation)",
     &VariationParams::td3_noise, 0.0, kInf},
    {"td3.noise_clip", "TD3: clip of the smoothing noise", &VariationParams::td3_noise_clip, 0.0,
     kInf},
    {"td3.policy_delay", "TD3: critic steps per greedy-actor step (whole number)",
     &VariationParams::td3_policy_delay, 1.0, 1e6},
    {"td3.buffer", "TD3: replay buffer capacity in transitions (whole number)",
     &VariationParams::td3_buffer, 1.0, 1e10},
};

void check(const VariationParams& p) {
  for (const OperatorParam& param : kParams) {
    const std::string key = param.key;
    const bool whole = key == "pg.steps" || key == "pg.batch" || key == "pg.agents" ||
                       key == "td3.critic_steps" || key == "td3.batch" || key == "td3.hidden" ||
                       key == "td3.policy_delay" || key == "td3.buffer";
    const double v = p.*param.field;
    if (whole && v != std::floor(v)) {
      throw InputError(key + " = " + std::to_string(v) + " is invalid (must be a whole number)");
    }
  }
}

}  // namespace

constinit const OperatorDef kPolicyGradientOperator = {
    .name = "pg",
    .help = "batch share of policy-gradient variation, PGA-ME (default: 0; robots only)",
    .purpose = Purpose::kPolicyGradient,
    .max_group = std::numeric_limits<std::size_t>::max() / 4,
    .make = make,
    .params = kParams,
    .check = check,
    .needs_learner = true,
};

}  // namespace mixme
