#include "mixme/pga/td3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

std::vector<std::size_t> agent_sizes(const std::vector<PgaAgent>& agents) {
  std::vector<std::size_t> sizes;
  sizes.reserve(agents.size());
  for (const PgaAgent& a : agents) sizes.push_back(a.shape.parameter_count());
  return sizes;
}

void soft_update(std::vector<Gene>* target, const std::vector<Gene>& source, double tau) {
  const float t = static_cast<float>(tau), keep = static_cast<float>(1.0 - tau);
  for (std::size_t k = 0; k < source.size(); ++k) {
    (*target)[k] = keep * (*target)[k] + t * source[k];
  }
}

void put_adam(std::string* out, const Adam& adam) {
  std::ostringstream s;
  adam.save(s);
  const std::string bytes = s.str();
  put_u64(out, bytes.size());
  out->append(bytes);
}

void get_adam(const std::string& in, std::size_t* pos, Adam* adam) {
  const std::uint64_t n = get_u64(in, pos);
  if (in.size() < *pos + n) throw InputError("gradient state: truncated bytes");
  std::istringstream s(in.substr(*pos, n));
  adam->load(s);
  *pos += n;
}

void put_genes(std::string* out, const std::vector<Gene>& genes) {
  put_u64(out, genes.size());
  put_floats(out, genes.data(), genes.size());
}

void get_genes(const std::string& in, std::size_t* pos, std::vector<Gene>* genes) {
  if (get_u64(in, pos) != genes->size()) {
    throw InputError(
        "gradient state: stored networks of another size (policy.hidden or "
        "td3.hidden changed?)");
  }
  get_floats(in, pos, genes->data(), genes->size());
}

}  // namespace

Td3::Td3(std::vector<PgaAgent> agents, TransitionShape shape, Td3Config config)
    : agents_(std::move(agents)),
      shape_(shape),
      config_(config),
      layout_(agent_sizes(agents_)),
      critic_adam_(1, {config.critic_lr}),
      actor_adam_(1, {config.actor_lr}) {
  std::size_t obs = 0;
  for (const PgaAgent& a : agents_) {
    if (a.obs_offset != obs || a.shape.output != a.actuators.size()) {
      throw std::invalid_argument(
          "Td3: agents' observations must tile obs in order, one output per actuator");
    }
    obs += a.shape.input;
    for (std::size_t c : a.actuators) {
      if (c >= shape_.action)
        throw std::invalid_argument("Td3: actuator column outside the joint action");
    }
  }
  if (obs != shape_.obs)
    throw std::invalid_argument("Td3: agents' observations do not make shape.obs");
  if (config_.batch == 0 || config_.policy_delay == 0 || config_.hidden == 0) {
    throw std::invalid_argument("Td3: batch, policy_delay and hidden must be >= 1");
  }
  head_shape_.input = shape_.state + shape_.action;
  head_shape_.hidden = {config_.hidden, config_.hidden};
  head_shape_.output = 1;
  head_genes_ = head_shape_.parameter_count();
  critic_.assign(2 * head_genes_, 0.0f);
  target_critic_ = critic_;
  actor_.assign(layout_.total(), 0.0f);
  target_actor_ = actor_;
  critic_adam_ = Adam(critic_.size(), {config_.critic_lr});
  actor_adam_ = Adam(actor_.size(), {config_.actor_lr});
  for (const PgaAgent& a : agents_) {
    agent_nets_.emplace_back(a.shape, MlpHead::kTanh);
    agent_obs_.emplace_back();
    agent_out_.emplace_back();
    agent_grad_.emplace_back();
  }
  heads_.emplace_back(head_shape_, MlpHead::kLinear);
  heads_.emplace_back(head_shape_, MlpHead::kLinear);
  grad_critic_.assign(critic_.size(), 0.0f);
  grad_team_.assign(actor_.size(), 0.0f);
}

void Td3::initialise(const Gene* team, std::uint64_t seed) {
  std::copy(team, team + layout_.total(), actor_.begin());
  target_actor_ = actor_;
  Rng rng = Rng::stream(seed, Purpose::kCritic, std::numeric_limits<std::uint64_t>::max(), 0);
  lecun_uniform_init(head_shape_, rng, critic_.data());
  lecun_uniform_init(head_shape_, rng, critic_.data() + head_genes_);
  target_critic_ = critic_;
  critic_adam_.reset();
  actor_adam_.reset();
  steps_ = 0;
  initialised_ = true;
}

void Td3::gather(const ReplayBuffer& buffer, const std::size_t* rows, std::size_t n) {
  const TransitionShape& sh = shape_;
  s_.resize(n * sh.state);
  o_.resize(n * sh.obs);
  a_.resize(n * sh.action);
  r_.resize(n);
  s2_.resize(n * sh.state);
  o2_.resize(n * sh.obs);
  d_.resize(n);
  t_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const float* row = buffer.row(rows[b]);
    std::copy(row, row + sh.state, s_.begin() + b * sh.state);
    std::copy(row + sh.obs_at(), row + sh.obs_at() + sh.obs, o_.begin() + b * sh.obs);
    std::copy(row + sh.action_at(), row + sh.action_at() + sh.action, a_.begin() + b * sh.action);
    r_[b] = row[sh.reward_at()];
    std::copy(row + sh.next_state_at(), row + sh.next_state_at() + sh.state,
              s2_.begin() + b * sh.state);
    std::copy(row + sh.next_obs_at(), row + sh.next_obs_at() + sh.obs, o2_.begin() + b * sh.obs);
    d_[b] = row[sh.done_at()];
    t_[b] = row[sh.truncated_at()];
  }
}

void Td3::act(const Gene* team, const float* obs, std::size_t n, float* joint) {
  std::fill(joint, joint + n * shape_.action, 0.0f);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const PgaAgent& ag = agents_[i];
    const std::size_t in = ag.shape.input, out = ag.shape.output;
    std::vector<float>& x = agent_obs_[i];
    std::vector<float>& y = agent_out_[i];
    x.resize(n * in);
    y.resize(n * out);
    for (std::size_t b = 0; b < n; ++b) {
      std::copy(obs + b * shape_.obs + ag.obs_offset, obs + b * shape_.obs + ag.obs_offset + in,
                x.begin() + b * in);
    }
    agent_nets_[i].forward(team + layout_.agent_offset(i), x.data(), n, y.data());
    for (std::size_t b = 0; b < n; ++b) {
      for (std::size_t j = 0; j < out; ++j)
        joint[b * shape_.action + ag.actuators[j]] = y[b * out + j];
    }
  }
}

void Td3::critic_input(const float* state, const float* joint, std::size_t n) {
  const std::size_t w = shape_.state + shape_.action;
  input_.resize(n * w);
  for (std::size_t b = 0; b < n; ++b) {
    std::copy(state + b * shape_.state, state + (b + 1) * shape_.state, input_.begin() + b * w);
    std::copy(joint + b * shape_.action, joint + (b + 1) * shape_.action,
              input_.begin() + b * w + shape_.state);
  }
}

void Td3::q1_action_gradient(const Gene* critic, std::size_t n) {
  const std::size_t w = shape_.state + shape_.action;
  q1_.resize(n);
  heads_[0].forward(critic, input_.data(), n, q1_.data());
  grad_q_.assign(n, -1.0f / static_cast<float>(n));
  grad_input_.resize(n * w);
  heads_[0].backward(grad_q_.data(), nullptr, grad_input_.data());
  grad_joint_.resize(n * shape_.action);
  for (std::size_t b = 0; b < n; ++b) {
    std::copy(grad_input_.begin() + b * w + shape_.state, grad_input_.begin() + (b + 1) * w,
              grad_joint_.begin() + b * shape_.action);
  }
}

Gene* Td3::agent_backward(std::size_t i, std::size_t n) {
  const PgaAgent& ag = agents_[i];
  const std::size_t out = ag.shape.output;
  std::vector<float>& g = agent_grad_[i];
  g.resize(n * out);
  for (std::size_t b = 0; b < n; ++b) {
    for (std::size_t k = 0; k < out; ++k)
      g[b * out + k] = grad_joint_[b * shape_.action + ag.actuators[k]];
  }
  Gene* grad = grad_team_.data() + layout_.agent_offset(i);
  agent_nets_[i].backward(g.data(), grad, nullptr);
  return grad;
}

void Td3::train(const ReplayBuffer& buffer, std::uint64_t seed, std::uint64_t iteration,
                std::size_t steps) {
  if (!initialised_) throw std::logic_error("Td3::train before initialise");
  if (buffer.size() == 0 || steps == 0) return;
  const std::size_t n = config_.batch;
  std::vector<std::size_t> rows;
  const float gamma = static_cast<float>(config_.discount);
  const double noise = config_.noise, clip = config_.noise_clip;
  for (std::size_t j = 0; j < steps; ++j) {
    Rng rng = Rng::stream(seed, Purpose::kCritic, iteration, j);
    buffer.sample(rng, n, &rows);
    gather(buffer, rows.data(), n);
    // Target: smoothed target-actor actions at s', the smaller target Q.
    joint_.resize(n * shape_.action);
    act(target_actor_.data(), o2_.data(), n, joint_.data());
    for (float& a : joint_) {
      const double e = std::clamp(noise * rng.normal(), -clip, clip);
      a = static_cast<float>(std::clamp(static_cast<double>(a) + e, -1.0, 1.0));
    }
    critic_input(s2_.data(), joint_.data(), n);
    q1_.resize(n);
    q2_.resize(n);
    heads_[0].forward(target_critic_.data(), input_.data(), n, q1_.data());
    heads_[1].forward(target_critic_.data() + head_genes_, input_.data(), n, q2_.data());
    y_.resize(n);
    for (std::size_t b = 0; b < n; ++b) {
      y_[b] = r_[b] + (1.0f - d_[b]) * gamma * std::min(q1_[b], q2_[b]);
    }
    // Critic step on both heads.
    critic_input(s_.data(), a_.data(), n);
    grad_q_.resize(n);
    for (int h = 0; h < 2; ++h) {
      std::vector<float>& q = h == 0 ? q1_ : q2_;
      heads_[h].forward(critic_.data() + h * head_genes_, input_.data(), n, q.data());
      for (std::size_t b = 0; b < n; ++b) {
        const float mask = 1.0f - t_[b];
        grad_q_[b] = 2.0f * mask * mask * (q[b] - y_[b]) / static_cast<float>(n);
      }
      heads_[h].backward(grad_q_.data(), grad_critic_.data() + h * head_genes_, nullptr);
    }
    critic_adam_.step(critic_.data(), grad_critic_.data());
    soft_update(&target_critic_, critic_, config_.tau);
    // Delayed greedy-actor step (QDax: when steps % policy_delay == 0, counted before the
    // increment) on the updated critic.
    if (steps_ % config_.policy_delay == 0) {
      act(actor_.data(), o_.data(), n, joint_.data());
      critic_input(s_.data(), joint_.data(), n);
      q1_action_gradient(critic_.data(), n);
      for (std::size_t i = 0; i < agents_.size(); ++i) agent_backward(i, n);
      actor_adam_.step(actor_.data(), grad_team_.data());
      soft_update(&target_actor_, actor_, config_.tau);
    }
    ++steps_;
  }
}

void Td3::policy_gradient(const ReplayBuffer& buffer, const std::vector<std::size_t>& batches,
                          std::size_t batch, std::size_t steps, double learning_rate,
                          const std::vector<std::uint8_t>& vary, const Gene* parent, Gene* child) {
  std::copy(parent, parent + layout_.total(), child);
  if (steps == 0 || buffer.size() == 0) return;
  std::vector<Adam> adams;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    adams.emplace_back(vary[i] ? layout_.agent_size(i) : 1, AdamConfig{learning_rate});
  }
  const std::size_t n = batch;
  for (std::size_t s = 0; s < steps; ++s) {
    gather(buffer, batches.data() + s * n, n);
    joint_.resize(n * shape_.action);
    act(child, o_.data(), n, joint_.data());
    critic_input(s_.data(), joint_.data(), n);
    q1_action_gradient(critic_.data(), n);
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      if (vary[i]) adams[i].step(child + layout_.agent_offset(i), agent_backward(i, n));
    }
  }
}

double Td3::mean_q1(const ReplayBuffer& buffer, const std::vector<std::size_t>& rows,
                    const Gene* team) {
  const std::size_t n = rows.size();
  gather(buffer, rows.data(), n);
  joint_.resize(n * shape_.action);
  act(team, o_.data(), n, joint_.data());
  critic_input(s_.data(), joint_.data(), n);
  q1_.resize(n);
  heads_[0].forward(critic_.data(), input_.data(), n, q1_.data());
  double sum = 0.0;
  for (float q : q1_) sum += q;
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

void Td3::q_values(const float* input, std::size_t n, float* out) {
  q1_.resize(n);
  q2_.resize(n);
  heads_[0].forward(critic_.data(), input, n, q1_.data());
  heads_[1].forward(critic_.data() + head_genes_, input, n, q2_.data());
  for (std::size_t b = 0; b < n; ++b) {
    out[2 * b] = q1_[b];
    out[2 * b + 1] = q2_[b];
  }
}

void Td3::save(std::string* out) const {
  out->append("MXTD3001", 8);
  put_u64(out, initialised_ ? 1 : 0);
  put_u64(out, steps_);
  put_genes(out, critic_);
  put_genes(out, target_critic_);
  put_genes(out, actor_);
  put_genes(out, target_actor_);
  put_adam(out, critic_adam_);
  put_adam(out, actor_adam_);
}

void Td3::load(const std::string& in, std::size_t* pos) {
  if (in.compare(*pos, 8, "MXTD3001") != 0) {
    throw InputError("gradient state: the TD3 networks' header is missing or damaged");
  }
  *pos += 8;
  initialised_ = get_u64(in, pos) != 0;
  steps_ = get_u64(in, pos);
  get_genes(in, pos, &critic_);
  get_genes(in, pos, &target_critic_);
  get_genes(in, pos, &actor_);
  get_genes(in, pos, &target_actor_);
  get_adam(in, pos, &critic_adam_);
  get_adam(in, pos, &actor_adam_);
}

bool Td3::operator==(const Td3& o) const {
  return initialised_ == o.initialised_ && steps_ == o.steps_ && critic_ == o.critic_ &&
         target_critic_ == o.target_critic_ && actor_ == o.actor_ &&
         target_actor_ == o.target_actor_ && critic_adam_ == o.critic_adam_ &&
         actor_adam_ == o.actor_adam_;
}

}  // namespace mixme
