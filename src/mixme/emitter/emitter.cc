#include "mixme/emitter/emitter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"
#include "mixme/variation/cpu_dispatch.h"

#if MIXME_AVX2_DISPATCH
#include <immintrin.h>
#endif

namespace mixme {
namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // the increments of Rng and mix64
constexpr std::uint64_t kNoState[4] = {};                 // placeholder state, overwritten

#if MIXME_AVX2_DISPATCH
// x * c mod 2^64 per 64-bit lane (AVX2 has no 64-bit multiply): lo(x) lo(c) + (hi(x) lo(c) +
// lo(x) hi(c)) 2^32, the high product dropping out mod 2^64.
MIXME_TARGET_AVX2 inline __m256i mul_const_avx2(__m256i x, std::uint64_t c) {
  const __m256i c_lo = _mm256_set1_epi64x(static_cast<long long>(c & 0xffffffffULL));
  const __m256i c_hi = _mm256_set1_epi64x(static_cast<long long>(c >> 32));
  const __m256i cross =
      _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(x, 32), c_lo), _mm256_mul_epu32(x, c_hi));
  return _mm256_add_epi64(_mm256_mul_epu32(x, c_lo), _mm256_slli_epi64(cross, 32));
}

// mix64 (core/rng.h) per lane.
MIXME_TARGET_AVX2 inline __m256i mix64_avx2(__m256i x) {
  x = _mm256_add_epi64(x, _mm256_set1_epi64x(static_cast<long long>(kGolden)));
  x = mul_const_avx2(_mm256_xor_si256(x, _mm256_srli_epi64(x, 30)), 0xbf58476d1ce4e5b9ULL);
  x = mul_const_avx2(_mm256_xor_si256(x, _mm256_srli_epi64(x, 27)), 0x94d049bb133111ebULL);
  return _mm256_xor_si256(x, _mm256_srli_epi64(x, 31));
}

// The states of Rng::stream_at(prefix, b + j), j < 4, lane j: stream_at is Rng(mix64(prefix ^
// b)), and Rng(seed)'s word k is mix64(seed + (k + 1) kGolden).
MIXME_TARGET_AVX2 void stream_states_avx2(std::uint64_t prefix, std::uint64_t b,
                                          std::uint64_t states[4][4]) {
  const __m256i index = _mm256_add_epi64(_mm256_set1_epi64x(static_cast<long long>(b)),
                                         _mm256_setr_epi64x(0, 1, 2, 3));
  __m256i x =
      mix64_avx2(_mm256_xor_si256(index, _mm256_set1_epi64x(static_cast<long long>(prefix))));
  __m256i w[4];  // w[k] lane j: word k of stream j
  for (std::size_t k = 0; k < 4; ++k) {
    x = _mm256_add_epi64(x, _mm256_set1_epi64x(static_cast<long long>(kGolden)));
    w[k] = mix64_avx2(x);
  }
  // 4 x 4 transpose: row j = the 4 words of stream j.
  const __m256i t0 = _mm256_unpacklo_epi64(w[0], w[1]), t1 = _mm256_unpackhi_epi64(w[0], w[1]);
  const __m256i t2 = _mm256_unpacklo_epi64(w[2], w[3]), t3 = _mm256_unpackhi_epi64(w[2], w[3]);
  const __m256i rows[4] = {
      _mm256_permute2x128_si256(t0, t2, 0x20), _mm256_permute2x128_si256(t1, t3, 0x20),
      _mm256_permute2x128_si256(t0, t2, 0x31), _mm256_permute2x128_si256(t1, t3, 0x31)};
  for (std::size_t j = 0; j < 4; ++j) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(states[j]), rows[j]);
  }
}
#endif

// rngs[j] = Rng::stream_at(prefix, b + j) for j < count (<= 4), four at once with AVX2.
inline void streams_at(std::uint64_t prefix, std::uint64_t b, std::size_t count, Rng* rngs) {
#if MIXME_AVX2_DISPATCH
  if (use_avx2()) {
    std::uint64_t states[4][4];
    stream_states_avx2(prefix, b, states);
    for (std::size_t j = 0; j < count; ++j) rngs[j] = Rng::from_state(states[j]);
    return;
  }
#endif
  for (std::size_t j = 0; j < count; ++j) rngs[j] = Rng::stream_at(prefix, b + j);
}

std::string mix_key(std::size_t k) { return std::string("mix.") + operator_def(k).name; }

// Parents per offspring of operator k on a team of `agents` agents.
std::size_t parents_of(std::size_t k, std::size_t agents) {
  const std::size_t n = operator_def(k).parents;
  return n == 0 ? agents : n;
}

}  // namespace

std::vector<Operator> reported_operators(const Proportions& proportions) {
  std::vector<Operator> ops;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    if (operator_def(k).always_in_metrics || proportions.share[k] > 0.0) {
      ops.push_back(static_cast<Operator>(k));
    }
  }
  return ops;
}

Emitter::Emitter(VariationParams params, Proportions proportions)
    : params_(params), proportions_(proportions) {
  validate(params_);
  double total = 0.0;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const double s = proportions_.share[k];
    if (!std::isfinite(s) || s < 0.0) {
      throw InputError(mix_key(k) + " = " + std::to_string(s) +
                       " is invalid (must be finite and >= 0)");
    }
    total += s;
  }
  if (!(total > 0.0)) {
    std::string keys;
    for (std::size_t k = 0; k < num_operators(); ++k) keys += (k ? ", " : "") + mix_key(k);
    throw InputError(keys + " are all 0 (at least one must be > 0)");
  }
}

std::array<std::size_t, kMaxOperators> Emitter::split(std::size_t batch_size) const {
  const auto& s = proportions_.share;
  const std::size_t num_ops = num_operators();
  double total = 0.0;
  for (std::size_t k = 0; k < num_ops; ++k) total += s[k];
  std::array<std::size_t, kMaxOperators> counts{};
  std::array<double, kMaxOperators> remainder{};
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < num_ops; ++k) {
    const double quota = static_cast<double>(batch_size) * s[k] / total;
    // Snap quotas that are integers up to rounding (e.g. 3 * (1/3) / 1).
    double whole = std::floor(quota + 1e-9);
    counts[k] = static_cast<std::size_t>(whole);
    remainder[k] = s[k] > 0.0 ? quota - whole : -1.0;
    assigned += counts[k];
  }
  while (assigned < batch_size) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < num_ops; ++k) {
      if (remainder[k] > remainder[best] + 1e-9) best = k;
    }
    ++counts[best];
    remainder[best] = -1.0;
    ++assigned;
  }
  while (assigned > batch_size) {  // only possible through the snap above
    for (std::size_t k = num_ops; k-- > 0;) {
      if (counts[k] > 0 && assigned > batch_size) {
        --counts[k];
        --assigned;
      }
    }
  }
  return counts;
}

void Emitter::check_layout(const TeamLayout& layout) const {
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const OperatorDef& def = operator_def(k);
    if (proportions_.share[k] > 0.0 && layout.num_agents() < def.min_agents) {
      throw InputError(mix_key(k) + " = " + std::to_string(proportions_.share[k]) +
                       " needs a team of at least " + std::to_string(def.min_agents) +
                       " agents (this task has " + std::to_string(layout.num_agents()) + "); set " +
                       mix_key(k) + " to 0 or use more agents");
    }
  }
}

void Emitter::ask(const Archive& archive, std::uint64_t seed, std::uint64_t iteration,
                  std::size_t batch_size, TeamBatch* out, std::vector<Operator>* ops,
                  GradientLearner* learner) const {
  const TeamLayout& layout = archive.layout();
  check_layout(layout);
  if (archive.num_filled() == 0) throw std::logic_error("Emitter::ask: the archive is empty");
  if (!(out->layout() == layout)) {
    *out = TeamBatch(layout, batch_size);
  } else if (out->size() != batch_size) {
    out->resize(batch_size);
  }
  ops->resize(batch_size);
  const std::size_t genes = layout.total();
  const auto counts = split(batch_size);
  const std::size_t agents = layout.num_agents();
  std::array<std::size_t, kMaxOperators> num_parents_of;
  std::size_t stride = 1;       // parent cells kept per slot
  std::size_t group_slots = 1;  // most children of one make() call
  std::size_t group_parents = 1;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    num_parents_of[k] = parents_of(k, agents);
    stride = std::max(stride, num_parents_of[k]);
    const std::size_t group =
        std::min(operator_def(k).max_group, std::max<std::size_t>(batch_size, 1));
    group_slots = std::max(group_slots, group);
    group_parents = std::max(group_parents, group * num_parents_of[k]);
  }
  group_parents_.resize(group_parents);
  group_children_.resize(group_slots);
  group_rngs_.resize(group_slots, Rng(0));

  // Pass 1: slot operators and parents (stream kParents, iteration, b), kept as team pointers.
  parent_teams_.resize(batch_size * stride);
  const std::uint64_t parents_prefix = Rng::stream_prefix(seed, Purpose::kParents, iteration);
  for (std::size_t k = 0, b = 0; k < num_operators(); ++k) {
    for (std::size_t j = 0; j < counts[k]; ++j, ++b) (*ops)[b] = static_cast<Operator>(k);
  }
  for (std::size_t first = 0; first < batch_size; first += 4) {
    const std::size_t n = std::min<std::size_t>(4, batch_size - first);
    Rng rngs[4] = {Rng::from_state(kNoState), Rng::from_state(kNoState), Rng::from_state(kNoState),
                   Rng::from_state(kNoState)};
    streams_at(parents_prefix, first, n, rngs);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t b = first + j;
      for (std::size_t p = 0; p < num_parents_of[(*ops)[b]]; ++p) {
        parent_teams_[b * stride + p] = archive.team(archive.sample(rngs[j]));
      }
    }
  }

  // Pass 2: the offspring, in groups of consecutive slots of one operator (up to its
  // max_group); the parents of slot b + kLookahead are fetched meanwhile: the first
  // kPrefetchBytes of each (the hardware prefetcher does the rest), four lines per step.
  constexpr std::size_t kLookahead = 4;
  constexpr std::size_t kPrefetchBytes = 1024;
  constexpr std::size_t kLine = 64;
  const std::size_t lines = (std::min(kPrefetchBytes, genes * sizeof(Gene)) + kLine - 1) / kLine;
  auto prefetch = [&](std::size_t b) {
    const std::size_t num_parents = num_parents_of[(*ops)[b]];
    for (std::size_t p = 0; p < num_parents; ++p) {
      const auto* team = reinterpret_cast<const char*>(parent_teams_[b * stride + p]);
      std::size_t line = 0;
      for (; line + 4 <= lines; line += 4, team += 4 * kLine) {
        __builtin_prefetch(team);
        __builtin_prefetch(team + kLine);
        __builtin_prefetch(team + 2 * kLine);
        __builtin_prefetch(team + 3 * kLine);
      }
      switch (lines - line) {
        case 3:
          __builtin_prefetch(team + 2 * kLine);
          [[fallthrough]];
        case 2:
          __builtin_prefetch(team + kLine);
          [[fallthrough]];
        case 1:
          __builtin_prefetch(team);
          break;
        default:
          break;
      }
    }
  };
  std::array<std::uint64_t, kMaxOperators> prefixes;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    prefixes[k] = Rng::stream_prefix(seed, operator_def(k).purpose, iteration);
  }
  std::size_t prefetched = 0;  // slots [0, prefetched) have been prefetched
  auto prefetch_until = [&](std::size_t end) {
    for (end = std::min(end, batch_size); prefetched < end; ++prefetched) prefetch(prefetched);
  };
  for (std::size_t b = 0; b < batch_size;) {
    const Operator op = (*ops)[b];
    const OperatorDef& def = operator_def(op);
    const std::size_t num_parents = num_parents_of[op];
    std::size_t count = 1;
    while (count < def.max_group && b + count < batch_size && (*ops)[b + count] == op) ++count;
    prefetch_until(b + count + kLookahead);
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t p = 0; p < num_parents; ++p) {
        group_parents_[k * num_parents + p] = parent_teams_[(b + k) * stride + p];
      }
      group_children_[k] = out->team(b + k);
    }
    for (std::size_t k = 0; k < count; k += 4) {
      streams_at(prefixes[op], b + k, std::min<std::size_t>(4, count - k), group_rngs_.data() + k);
    }
    def.make({count, num_parents, group_parents_.data(), group_children_.data(), &layout, &params_,
              group_rngs_.data(), learner, seed, iteration});
    b += count;
  }
}

}  // namespace mixme
