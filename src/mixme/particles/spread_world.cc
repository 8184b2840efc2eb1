#include "mixme/particles/spread_world.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "mixme/core/enum_names.h"
#include "mixme/core/error.h"

namespace mixme {

namespace {

using C = SpreadConstants;

// Beyond this centre distance two agents' contact force is exactly zero in double precision:
// pen = k * log1p(exp(-(d - 2r) / k)) and exp underflows to 0 once (d - 2r) / k > 745.2, i.e.
// d > 2r + 0.7452. Skipping those pairs changes no bit.
constexpr double kContactCutoff = 2.0 * C::kAgentSize + 0.75;

// A pair's contact force, judged without computing it (no sqrt, division or exp): whether
// adding it (the x, y components, +- to the two agents) would leave all four force
// components unchanged, so that skipping the pair gives the same bits.
//
// Let g >= 2^e be the smallest |component| of the two agents' forces so far. For
// d2 >= T(e)^2 with T(e) = 2r + k ln2 (55.5 - e) (k = 0.001 the contact margin), the
// reference computes dist = sqrt(d2) >= T(e) (1 - 2^-52) and x = -(dist - 2r) / k with
// -x log2(e) > 54 - e, so logaddexp0(x) <= exp(x) < 2^-(54 - e) (exp's 1-ulp error is far
// inside the factor 2 of slack), the penetration exp(x) k < 2^-(54 - e) 2^-9 and each
// component |100 dx / dist * penetration| < 2^7 2^-9 2^-(54 - e) = 2^(e - 56) <= g 2^-56:
// below half an ulp of every component (ulp(g) / 2 > g 2^-54), which rounds g + f back to g.
// Only e in [kMinExponent, kMaxExponent] is used (a zero, subnormal, huge or non-finite
// component: the pair is computed). Most pairs of a crowded world are a few agent sizes
// apart, where exp(x) ~ 1e-30 against forces ~ 1.
constexpr int kMinExponent = -64, kMaxExponent = 16;

struct NegligibleContactTable {
  double min_d2[kMaxExponent - kMinExponent + 1];
  NegligibleContactTable() {
    for (int e = kMinExponent; e <= kMaxExponent; ++e) {
      const double t = 2.0 * C::kAgentSize + C::kContactMargin * M_LN2 * (55.5 - e);
      min_d2[e - kMinExponent] = t * t;
    }
  }
};

// The exponent e of the smallest |component| (2^e <= g < 2^(e+1)), or kMaxExponent + 1
// when it is outside [kMinExponent, kMaxExponent] (zero, subnormal, huge, inf, NaN).
int smallest_force_exponent(const double* fa, const double* fb) {
  const double g = std::fmin(std::fmin(std::fabs(fa[0]), std::fabs(fa[1])),
                             std::fmin(std::fabs(fb[0]), std::fabs(fb[1])));
  std::uint64_t bits;
  std::memcpy(&bits, &g, sizeof(bits));
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  return (g >= 0.0 && e >= kMinExponent && e <= kMaxExponent) ? e : kMaxExponent + 1;
}

bool contact_is_negligible(double d2, const double* fa, const double* fb) {
  static const NegligibleContactTable table;
  const int e = smallest_force_exponent(fa, fb);
  return e <= kMaxExponent && d2 >= table.min_d2[e - kMinExponent];
}

}  // namespace

constexpr EnumName<SpreadActions> kSpreadActionsNames[] = {
    {SpreadActions::kContinuous, "continuous"},
    {SpreadActions::kDiscrete, "discrete"},
};

std::vector<std::string> spread_actions_names() { return enum_names(kSpreadActionsNames); }

const char* spread_actions_name(SpreadActions value) {
  return enum_name(kSpreadActionsNames, value);
}

SpreadActions parse_spread_actions(const std::string& name) {
  return parse_enum(kSpreadActionsNames, "particles.actions", name);
}

double logaddexp0(double x) {
  // numpy's npy_logaddexp(0, x). log1p(y) for y < 2^-54 is y (glibc returns its argument
  // there; the exact value y - y^2/2 + ... rounds to y), so the separated contacts skip it.
  if (x == 0.0) return M_LN2;
  const double tmp = 0.0 - x;
  if (tmp > 0.0) {
    const double y = std::exp(-tmp);
    return 0.0 + (y < 0x1p-54 ? y : std::log1p(y));
  }
  if (tmp <= 0.0) return x + std::log1p(std::exp(tmp));
  return tmp;  // NaN
}

int spread_argmax(const double* a) {
  int best = 0;
  for (int k = 1; k < static_cast<int>(C::kActionSize); ++k) {
    if (a[k] > a[best]) best = k;
  }
  return best;
}

void spread_discrete_force(int action, double u[2]) {
  u[0] = 0.0;
  u[1] = 0.0;
  if (action == 1) u[0] = -1.0;
  if (action == 2) u[0] = +1.0;
  if (action == 3) u[1] = -1.0;
  if (action == 4) u[1] = +1.0;
  u[0] *= C::kSensitivity;
  u[1] *= C::kSensitivity;
}

void spread_action_force(SpreadActions actions, const double* a, double u[2]) {
  if (actions == SpreadActions::kDiscrete) {
    spread_discrete_force(spread_argmax(a), u);
    return;
  }
  double c[C::kActionSize];
  for (std::size_t k = 0; k < C::kActionSize; ++k) c[k] = std::fmin(std::fmax(a[k], 0.0), 1.0);
  u[0] = 0.0;
  u[1] = 0.0;
  u[0] += c[1] - c[2];
  u[1] += c[3] - c[4];
  u[0] *= C::kSensitivity;
  u[1] *= C::kSensitivity;
}

SpreadWorld::SpreadWorld(std::size_t n, double local_ratio) : n_(n), local_ratio_(local_ratio) {
  if (n < kMinSpreadAgents || n > kMaxSpreadAgents) {
    throw InputError("config key 'agents' = " + std::to_string(n) + ": simple_spread takes " +
                     std::to_string(kMinSpreadAgents) + " to " + std::to_string(kMaxSpreadAgents) +
                     " agents");
  }
  if (!(local_ratio >= 0.0 && local_ratio <= 1.0)) {
    throw InputError("config key 'particles.local_ratio' must be in [0, 1], got " +
                     std::to_string(local_ratio));
  }
  pos_.assign(2 * n_, 0.0);
  vel_.assign(2 * n_, 0.0);
  landmarks_.assign(2 * n_, 0.0);
  force_.assign(2 * n_, 0.0);
  u_.assign(2 * n_, 0.0);
  nearest_.assign(n_, 0.0);
  rewards_.local.assign(n_, 0.0);
  rewards_.agent.assign(n_, 0.0);
}

void SpreadWorld::reset(Rng& rng) {
  for (std::size_t i = 0; i < n_; ++i) {
    pos_[2 * i] = rng.uniform(-1.0, 1.0);
    pos_[2 * i + 1] = rng.uniform(-1.0, 1.0);
    vel_[2 * i] = 0.0;
    vel_[2 * i + 1] = 0.0;
  }
  for (std::size_t l = 0; l < n_; ++l) {
    landmarks_[2 * l] = rng.uniform(-1.0, 1.0);
    landmarks_[2 * l + 1] = rng.uniform(-1.0, 1.0);
  }
  compute_rewards();
}

void SpreadWorld::set_state(const double* agent_pos, const double* agent_vel,
                            const double* landmark_pos) {
  for (std::size_t k = 0; k < 2 * n_; ++k) {
    pos_[k] = agent_pos[k];
    vel_[k] = agent_vel[k];
    landmarks_[k] = landmark_pos[k];
  }
  compute_rewards();
}

void SpreadWorld::step(const double* u) {
  // apply_action_force
  for (std::size_t k = 0; k < 2 * n_; ++k) force_[k] = u[k];
  // apply_environment_force: pairs a < b in order; landmarks do not collide.
  const double dist_min = C::kAgentSize + C::kAgentSize;
  const double k = C::kContactMargin;
  for (std::size_t a = 0; a < n_; ++a) {
    for (std::size_t b = a + 1; b < n_; ++b) {
      const double dx = pos_[2 * a] - pos_[2 * b];
      const double dy = pos_[2 * a + 1] - pos_[2 * b + 1];
      const double d2 = dx * dx + dy * dy;
      if (d2 > kContactCutoff * kContactCutoff) continue;  // the force is exactly 0
      if (contact_is_negligible(d2, &force_[2 * a], &force_[2 * b])) continue;
      const double dist = std::sqrt(d2);
      const double penetration = logaddexp0(-(dist - dist_min) / k) * k;
      const double fx = C::kContactForce * dx / dist * penetration;
      const double fy = C::kContactForce * dy / dist * penetration;
      force_[2 * a] = fx + force_[2 * a];
      force_[2 * a + 1] = fy + force_[2 * a + 1];
      force_[2 * b] = -fx + force_[2 * b];
      force_[2 * b + 1] = -fy + force_[2 * b + 1];
    }
  }
  // integrate_state (PettingZoo order: damping, force, position; no max speed)
  for (std::size_t i = 0; i < 2 * n_; ++i) {
    vel_[i] = vel_[i] * (1.0 - C::kDamping);
    vel_[i] += (force_[i] / C::kMass) * C::kDt;
    pos_[i] += vel_[i] * C::kDt;
  }
  compute_rewards();
}

void SpreadWorld::step_actions(SpreadActions actions, const double* a) {
  for (std::size_t i = 0; i < n_; ++i) {
    spread_action_force(actions, a + i * C::kActionSize, u_.data() + 2 * i);
  }
  step(u_.data());
}

double SpreadWorld::nearest_landmark_distance(std::size_t i) const { return nearest_[i]; }

void SpreadWorld::compute_rewards() {
  // global_reward: for each landmark, the distance of the nearest agent. sqrt is correctly
  // rounded and monotone, so min_i sqrt(d2_i) = sqrt(min_i d2_i): one sqrt per landmark (and
  // per agent for its nearest landmark), the same bits as the reference's min of distances.
  for (std::size_t i = 0; i < n_; ++i) nearest_[i] = INFINITY;
  double global = 0.0;
  for (std::size_t l = 0; l < n_; ++l) {
    const double lx = landmarks_[2 * l], ly = landmarks_[2 * l + 1];
    double best = INFINITY;
    for (std::size_t i = 0; i < n_; ++i) {
      const double dx = pos_[2 * i] - lx;
      const double dy = pos_[2 * i + 1] - ly;
      const double d2 = dx * dx + dy * dy;
      best = d2 < best ? d2 : best;
      nearest_[i] = d2 < nearest_[i] ? d2 : nearest_[i];
    }
    global -= std::sqrt(best);
  }
  for (std::size_t i = 0; i < n_; ++i) nearest_[i] = std::sqrt(nearest_[i]);
  rewards_.global = global;
  // reward(agent): -1 per other agent in collision (dist < r_i + r_j). A pair with d2 >= 0.1
  // has dist >= 0.316 > 0.3: no sqrt needed to tell.
  const double dist_min = C::kAgentSize + C::kAgentSize;
  for (std::size_t i = 0; i < n_; ++i) rewards_.local[i] = 0.0;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = i + 1; j < n_; ++j) {
      const double dx = pos_[2 * i] - pos_[2 * j];
      const double dy = pos_[2 * i + 1] - pos_[2 * j + 1];
      const double d2 = dx * dx + dy * dy;
      if (d2 < 0.1 && std::sqrt(d2) < dist_min) {
        rewards_.local[i] -= 1.0;
        rewards_.local[j] -= 1.0;
        ++pairs;
      }
    }
  }
  rewards_.colliding_pairs = pairs;
  double team = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    rewards_.agent[i] = global * (1.0 - local_ratio_) + rewards_.local[i] * local_ratio_;
    team += rewards_.agent[i];
  }
  rewards_.team = team;
}

namespace {

// out[2k], out[2k + 1] = xy[2k] - px, xy[2k + 1] - py for k < pairs: the positions of xy
// relative to (px, py), converted once. Straight-line pairs, so the compiler vectorises it.
template <typename T>
void relative_positions(const double* xy, std::size_t pairs, double px, double py, T* out) {
  for (std::size_t k = 0; k < pairs; ++k) {
    out[2 * k] = static_cast<T>(xy[2 * k] - px);
    out[2 * k + 1] = static_cast<T>(xy[2 * k + 1] - py);
  }
}

}  // namespace

template <typename T>
void SpreadWorld::observe_as(std::size_t i, T* out, bool communication) const {
  const double px = pos_[2 * i], py = pos_[2 * i + 1];
  out[0] = static_cast<T>(vel_[2 * i]);
  out[1] = static_cast<T>(vel_[2 * i + 1]);
  out[2] = static_cast<T>(px);
  out[3] = static_cast<T>(py);
  T* o = out + 4;
  relative_positions(landmarks_.data(), n_, px, py, o);  // every landmark
  o += 2 * n_;
  relative_positions(pos_.data(), i, px, py, o);  // the other agents, in index order
  o += 2 * i;
  relative_positions(pos_.data() + 2 * (i + 1), n_ - i - 1, px, py, o);
  o += 2 * (n_ - i - 1);
  if (!communication) return;
  std::fill(o, o + 2 * (n_ - 1), T(0));  // silent agents: communication zeros
}

void SpreadWorld::observe(std::size_t i, double* out) const { observe_as(i, out, true); }
void SpreadWorld::observe(std::size_t i, float* out) const { observe_as(i, out, true); }
void SpreadWorld::observe_moving_part(std::size_t i, float* out) const {
  observe_as(i, out, false);
}

}  // namespace mixme
