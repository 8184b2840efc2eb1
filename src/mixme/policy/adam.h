#pragma once
// Adam (Kingma & Ba 2015, bias-corrected) over a gene vector, as optax.adam:
//   m <- b1 m + (1 - b1) g,  v <- b2 v + (1 - b2) g^2,  t <- t + 1,
//   p <- p - lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
// QDax's PGA-ME uses lr 3e-4 for the critic and the greedy actor and lr 1e-3 for the
// policy-gradient offspring (shared/reference/PGA-ME.md); b1 0.9, b2 0.999, eps 1e-8.
// The state (m, v, t) is serialisable, for the checkpoint. Computed in float32 (as optax and
// torch) with the bias corrections in double; the same bits on every SIMD target
// (grad_adam_step in grad_kernels.h).

#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "mixme/core/types.h"

namespace mixme {

struct AdamConfig {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

inline constexpr double kAdamCriticLearningRate = 3e-4;
inline constexpr double kAdamPolicyGradientLearningRate = 1e-3;

class Adam {
 public:
  // size: number of genes. Throws InputError for a non-positive learning rate, betas outside
  // [0, 1) or a non-positive epsilon.
  Adam(std::size_t size, AdamConfig config = {});

  // One step: params (size() genes) move against grad (size() genes).
  void step(Gene* params, const Gene* grad);
  // Back to t = 0 with zero moments (a fresh optimiser, as QDax's per-parent Adam).
  void reset();

  std::size_t size() const { return m_.size(); }
  std::uint64_t steps() const { return t_; }
  const AdamConfig& config() const { return config_; }
  const std::vector<float>& first_moment() const { return m_; }
  const std::vector<float>& second_moment() const { return v_; }

  // Binary state: a magic "MXADAM01", the size, t, the config (4 doubles), m, v; all
  // little-endian. load() throws InputError on a bad magic, a truncated stream or a size
  // other than size().
  void save(std::ostream& out) const;
  void load(std::istream& in);

  bool operator==(const Adam& other) const;

 private:
  AdamConfig config_;
  std::vector<float> m_, v_;
  std::uint64_t t_ = 0;
};

}  // namespace mixme
