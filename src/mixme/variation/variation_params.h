#pragma once
// Parameters of the variation operators (config keys in brackets). Each field is listed,
// with its valid range, in its operator's entry of the operator table (operator_table.h).

namespace mixme {

struct VariationParams {
  // Polynomial mutation (Deb).
  double eta = 10.0;           // [eta] distribution index
  double mutation_rate = 0.1;  // [mutation_rate] probability that a gene is mutated
  double gene_low = -0.5;      // [gene_low] bounds of the mutation; untouched genes are
  double gene_high = 0.5;      // [gene_high] never clipped
  // Isoline (Iso+LineDD).
  double iso_sigma = 0.005;  // [iso_sigma]
  double line_sigma = 0.05;  // [line_sigma]
  // Gaussian mutation (pyribs GaussianEmitter, QDax isotropic Gaussian).
  double gaussian_sigma = 0.005;  // [gaussian.sigma]
  // Simulated binary crossover (Deb & Agrawal 1995).
  double sbx_eta = 15.0;  // [sbx.eta] distribution index
  double sbx_rate = 0.5;  // [sbx.rate] probability that a gene is crossed
  // Policy-gradient variation (PGA-ME, pga/): Adam steps of a parent's agents on the TD3
  // critic, and the critic's own training. Whole numbers are checked as such.
  // Defaults: QDax's PGA-ME, except four scaled for a CPU budget (docs/ALGORITHM-NOTES.md,
  // "PGA-ME at CPU scale": QDax's values cost 16-22x a Mix-ME iteration on one core).
  double pg_steps = 10.0;           // [pg.steps] Adam steps per offspring (QDax: 100)
  double pg_learning_rate = 1e-3;   // [pg.learning_rate]
  double pg_batch = 64.0;           // [pg.batch] transitions per step, shared (QDax: 256)
  double pg_agents = 0.0;           // [pg.agents] agents varied per offspring; 0 = all
  double td3_critic_steps = 100.0;  // [td3.critic_steps] per iteration (QDax: 300)
  double td3_batch = 128.0;         // [td3.batch] transitions per critic step (QDax: 256)
  double td3_hidden = 256.0;        // [td3.hidden] width of the critic's two hidden layers
  double td3_critic_lr = 3e-4;      // [td3.critic_lr]
  double td3_actor_lr = 3e-4;       // [td3.actor_lr] the greedy actor team's Adam
  double td3_discount = 0.99;       // [td3.discount]
  double td3_tau = 0.005;           // [td3.tau] soft update of the target networks
  double td3_noise = 0.2;           // [td3.noise] target policy smoothing
  double td3_noise_clip = 0.5;      // [td3.noise_clip]
  double td3_policy_delay = 2.0;    // [td3.policy_delay] critic steps per actor step
  double td3_buffer = 1e6;          // [td3.buffer] replay buffer capacity (transitions)
};

// Throws InputError naming the key and its valid range for any parameter outside its
// operator-table range (or non-finite), and for gene_high <= gene_low. Defined with the
// operator table (operator_table.cc).
void validate(const VariationParams& params);

}  // namespace mixme
