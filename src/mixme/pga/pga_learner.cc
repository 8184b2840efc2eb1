#include "mixme/pga/pga_learner.h"

#include <algorithm>
#include <exception>
#include <numeric>
#include <thread>

#include "mixme/core/error.h"
#include "mixme/core/system_memory.h"
#include "mixme/variation/operator.h"

namespace mixme {
namespace {

Td3Config td3_config(const VariationParams& p) {
  Td3Config c;
  c.hidden = static_cast<std::size_t>(p.td3_hidden);
  c.critic_lr = p.td3_critic_lr;
  c.actor_lr = p.td3_actor_lr;
  c.discount = p.td3_discount;
  c.tau = p.td3_tau;
  c.noise = p.td3_noise;
  c.noise_clip = p.td3_noise_clip;
  c.policy_delay = static_cast<std::size_t>(p.td3_policy_delay);
  c.batch = static_cast<std::size_t>(p.td3_batch);
  return c;
}

}  // namespace

std::vector<PgaAgent> pga_agents(const TransitionLayout& layout,
                                 const std::vector<std::size_t>& hidden) {
  std::vector<PgaAgent> agents;
  for (const TransitionAgent& t : layout.agents) {
    PgaAgent a;
    a.shape.input = t.obs_size;
    a.shape.hidden = hidden;
    a.shape.output = t.actions.size();
    a.obs_offset = t.obs_offset;
    a.actuators = t.actions;
    agents.push_back(std::move(a));
  }
  return agents;
}

std::uint64_t pga_learner_bytes(const TransitionShape& shape, const std::vector<PgaAgent>& agents,
                                const VariationParams& params) {
  const auto capacity = static_cast<std::uint64_t>(params.td3_buffer);
  std::uint64_t bytes = ReplayBuffer::bytes_for(shape, capacity);
  MlpShape head;
  head.input = shape.state + shape.action;
  const auto h = static_cast<std::size_t>(params.td3_hidden);
  head.hidden = {h, h};
  head.output = 1;
  std::uint64_t genes = 0;
  for (const PgaAgent& a : agents) genes = saturating_add(genes, a.shape.parameter_count());
  // Critic and actor: the networks, their targets, gradients and two Adam moments; the
  // MlpGrad copies and activations (about three more copies and batch x widths).
  const std::uint64_t critic = saturating_mul(2, head.parameter_count());
  bytes = saturating_add(bytes, saturating_mul(saturating_add(critic, genes), 8 * sizeof(float)));
  const auto batch = static_cast<std::uint64_t>(std::max(params.td3_batch, params.pg_batch));
  bytes = saturating_add(
      bytes, saturating_mul(saturating_mul(batch, 4 * (h + shape.row())), sizeof(float)));
  return bytes;
}

PgaLearner::PgaLearner(std::vector<PgaAgent> agents, TransitionShape shape,
                       const VariationParams& params, int threads)
    : params_(params),
      buffer_(shape, static_cast<std::size_t>(params.td3_buffer)),
      td3_(agents, shape, td3_config(params)),
      agents_(std::move(agents)),
      shape_(shape) {
  threads_ = threads > 0 ? static_cast<std::size_t>(threads)
                         : std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

void PgaLearner::learn(const TeamBatch& batch, const Evaluations& evals, std::uint64_t seed,
                       std::uint64_t iteration) {
  if (!evals.record_transitions || evals.transitions.size() != batch.size()) {
    throw InputError(
        "the policy-gradient operator (mix.pg > 0, methods pga-*) learns from the transitions "
        "of the task's own rollouts, and these evaluations carry none: evaluate with the "
        "task's evaluator (mixme train, also under mpirun; in Python MapElites.step() or run() "
        "without an evaluator)");
  }
  for (const Transitions& t : evals.transitions) buffer_.add(t);
  if (!td3_.initialised()) td3_.initialise(batch.team(0), seed);
  td3_.train(buffer_, seed, iteration, static_cast<std::size_t>(params_.td3_critic_steps));
}

void PgaLearner::vary(const OperatorCall& call, std::uint64_t seed, std::uint64_t iteration) {
  if (!td3_.initialised()) throw std::logic_error("PgaLearner::vary before the first learn()");
  const auto steps = static_cast<std::size_t>(params_.pg_steps);
  const auto n = static_cast<std::size_t>(params_.pg_batch);
  const std::size_t agents = call.layout->num_agents();
  // The first pg slot of the batch (the learner gets all of them in one call): the actor.
  std::copy(td3_.actor().begin(), td3_.actor().end(), call.children[0]);
  if (call.count < 2) return;
  batches_.resize(steps * n);
  std::vector<std::size_t> rows;
  for (std::size_t s = 0; s < steps && buffer_.size() > 0; ++s) {
    Rng rng = Rng::stream(seed, Purpose::kPgaBatch, iteration, s);
    buffer_.sample(rng, n, &rows);
    std::copy(rows.begin(), rows.end(), batches_.begin() + s * n);
  }
  const auto chosen = static_cast<std::size_t>(params_.pg_agents);
  // Children 1, 1 + T, 1 + 2T, ... on thread 0 (td3_), the others on worker copies of the
  // critic; every child depends only on its parent, its stream and the shared minibatches.
  const std::size_t children = call.count - 1;
  const std::size_t threads = std::min(threads_, children);
  auto work = [&](Td3& td3, std::size_t t) {
    std::vector<std::uint8_t> vary(agents, 1);
    std::vector<std::size_t> order(agents);
    for (std::size_t k = 1 + t; k < call.count; k += threads) {
      if (chosen > 0 && chosen < agents) {
        std::iota(order.begin(), order.end(), std::size_t{0});
        for (std::size_t j = 0; j < chosen; ++j) {  // partial Fisher-Yates
          const std::size_t pick = j + static_cast<std::size_t>(call.rngs[k].below(agents - j));
          std::swap(order[j], order[pick]);
        }
        std::fill(vary.begin(), vary.end(), 0);
        for (std::size_t j = 0; j < chosen; ++j) vary[order[j]] = 1;
      }
      td3.policy_gradient(buffer_, batches_, n, buffer_.size() > 0 ? steps : 0,
                          params_.pg_learning_rate, vary, call.parents[k], call.children[k]);
    }
  };
  while (workers_.size() + 1 < threads) {
    workers_.push_back(std::make_unique<Td3>(agents_, shape_, td3_config(params_)));
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  for (std::size_t t = 1; t < threads; ++t) {
    workers_[t - 1]->copy_critic_from(td3_);
    pool.emplace_back([&, t] {
      try {
        work(*workers_[t - 1], t);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  try {
    work(td3_, 0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

std::string PgaLearner::save() const {
  std::string out = "MXPGA001";
  td3_.save(&out);
  buffer_.save(&out);
  return out;
}

void PgaLearner::load(const std::string& bytes) {
  if (bytes.compare(0, 8, "MXPGA001") != 0) {
    throw InputError("gradient state: not a PGA-ME state (its header is missing or damaged)");
  }
  std::size_t pos = 8;
  td3_.load(bytes, &pos);
  buffer_.load(bytes, &pos);
  if (pos != bytes.size())
    throw InputError("gradient state: trailing bytes after the replay buffer");
}

}  // namespace mixme
