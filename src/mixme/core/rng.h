#pragma once
// Counter-based random streams. Every random draw in Mix-ME comes from a stream named by
// (run seed, purpose, a, b) -- typically a = iteration and b = offspring index -- so results
// never depend on thread scheduling, rank count or resume point.

#include <cstdint>

namespace mixme {

// What a stream is used for. Values are part of the on-disk reproducibility contract:
// never renumber, only append.
enum class Purpose : std::uint64_t {
  kInitialTeams = 1,     // random initial population (a = 0, b = offspring)
  kParents = 2,          // parent selection (a = iteration, b = offspring)
  kMutation = 3,         // polynomial mutation (a = iteration, b = offspring)
  kIsoline = 4,          // isoline variation (a = iteration, b = offspring)
  kCrossover = 5,        // team crossover (a = iteration, b = offspring)
  kOperatorSplit = 6,    // assignment of batch slots to operators (a = iteration)
  kEnvReset = 7,         // initial state of an episode (a = iteration, b = offspring*K + episode)
  kCentroids = 8,        // CVT samples and k-means (a = 0)
  kEvaluation = 9,       // re-evaluation / generalisation episodes (a = cell, b = episode)
  kTask = 10,            // task-specific randomness (a, b chosen by the task)
  kGaussian = 11,        // Gaussian mutation (a = iteration, b = offspring)
  kSbx = 12,             // simulated binary crossover (a = iteration, b = offspring)
  kPolicyGradient = 13,  // policy-gradient variation: agent subset (a = iteration, b = offspring)
  kPgaBatch = 14,        // its minibatches, shared by the batch (a = iteration, b = step)
  kCritic = 15,          // TD3 critic training: minibatch and noise (a = iteration, b = step)
  // Values from here on are left to operators registered outside the library
  // (register_operator, variation/operator_table.h); the library's never reach them.
  kFirstExternal = 1000,
};

// xoshiro256++ seeded through splitmix64 from the stream name. Cheap to construct (a few ns),
// so code makes a fresh stream per (purpose, iteration, offspring) instead of sharing one.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  // The stream named by (seed, purpose, a, b); distinct names give independent streams.
  static Rng stream(std::uint64_t seed, Purpose purpose, std::uint64_t a = 0, std::uint64_t b = 0);
  // stream(seed, purpose, a, b) in two steps, for loops over b: the prefix of (seed, purpose,
  // a) is computed once, then stream_at(prefix, b) == stream(seed, purpose, a, b).
  static std::uint64_t stream_prefix(std::uint64_t seed, Purpose purpose, std::uint64_t a);
  static Rng stream_at(std::uint64_t prefix, std::uint64_t b);

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < n / 2^64).
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64);
  }
  // Standard normal (Marsaglia polar method; the spare value is kept for the next call).
  double normal();

  // The xoshiro256++ state, for code that steps several streams in lockstep (SIMD) and puts
  // the advanced state back; next() after set_state(s) continues from s.
  void get_state(std::uint64_t out[4]) const {
    for (int k = 0; k < 4; ++k) out[k] = s_[k];
  }
  void set_state(const std::uint64_t in[4]) {
    for (int k = 0; k < 4; ++k) s_[k] = in[k];
  }
  // The generator in state `in` with no spare normal, as a stream is when just named:
  // from_state(s) with s from stream(...).get_state(s) is that stream. For code that seeds
  // several streams at once in vector registers (stream_at's words computed lane-wise).
  static Rng from_state(const std::uint64_t in[4]) {
    Rng rng{Unseeded{}};
    rng.set_state(in);
    return rng;
  }

 private:
  struct Unseeded {};
  explicit Rng(Unseeded /*unused*/) : s_{} {}
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// splitmix64 finaliser: a bijective 64-bit mix, used to derive stream keys.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) {
    x += 0x9e3779b97f4a7c15ULL;
    s = mix64(x);
  }
}

inline Rng Rng::stream_at(std::uint64_t prefix, std::uint64_t b) { return Rng(mix64(prefix ^ b)); }

}  // namespace mixme
