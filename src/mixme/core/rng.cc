#include "mixme/core/rng.h"

#include <cmath>

namespace mixme {

std::uint64_t Rng::stream_prefix(std::uint64_t seed, Purpose purpose, std::uint64_t a) {
  std::uint64_t key = mix64(seed);
  key = mix64(key ^ static_cast<std::uint64_t>(purpose));
  return mix64(key ^ a);
}

Rng Rng::stream(std::uint64_t seed, Purpose purpose, std::uint64_t a, std::uint64_t b) {
  return stream_at(stream_prefix(seed, purpose, a), b);
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

}  // namespace mixme
