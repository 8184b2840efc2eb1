#include "mixme/policy/adam.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "mixme/core/error.h"
#include "mixme/policy/grad_kernels.h"

namespace mixme {

namespace {

static_assert(std::endian::native == std::endian::little, "Adam state is stored little-endian");

constexpr char kMagic[8] = {'M', 'X', 'A', 'D', 'A', 'M', '0', '1'};

template <typename T>
void write_raw(std::ostream& out, const T* data, std::size_t count) {
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
}

template <typename T>
void read_raw(std::istream& in, T* data, std::size_t count) {
  in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
  if (!in) throw InputError("adam: truncated optimiser state");
}

void check(const AdamConfig& c) {
  if (!(c.learning_rate > 0.0) || !(c.beta1 >= 0.0 && c.beta1 < 1.0) ||
      !(c.beta2 >= 0.0 && c.beta2 < 1.0) || !(c.epsilon > 0.0)) {
    throw InputError("adam: learning rate " + std::to_string(c.learning_rate) + ", betas " +
                     std::to_string(c.beta1) + " and " + std::to_string(c.beta2) + ", epsilon " +
                     std::to_string(c.epsilon) + ": need lr > 0, 0 <= beta < 1, epsilon > 0");
  }
}

}  // namespace

Adam::Adam(std::size_t size, AdamConfig config) : config_(config), m_(size, 0.0f), v_(size, 0.0f) {
  check(config_);
}

void Adam::reset() {
  std::fill(m_.begin(), m_.end(), 0.0f);
  std::fill(v_.begin(), v_.end(), 0.0f);
  t_ = 0;
}

void Adam::step(Gene* params, const Gene* grad) {
  ++t_;
  const double t = static_cast<double>(t_);
  const double c1 = 1.0 / (1.0 - std::pow(config_.beta1, t));
  const double c2 = 1.0 / (1.0 - std::pow(config_.beta2, t));
  grad_adam_step(m_.size(), params, grad, m_.data(), v_.data(), static_cast<float>(config_.beta1),
                 static_cast<float>(1.0 - config_.beta1), static_cast<float>(config_.beta2),
                 static_cast<float>(1.0 - config_.beta2), static_cast<float>(c1),
                 static_cast<float>(c2), static_cast<float>(config_.learning_rate),
                 static_cast<float>(config_.epsilon));
}

void Adam::save(std::ostream& out) const {
  out.write(kMagic, sizeof(kMagic));
  const std::uint64_t size = m_.size();
  write_raw(out, &size, 1);
  write_raw(out, &t_, 1);
  const double config[4] = {config_.learning_rate, config_.beta1, config_.beta2, config_.epsilon};
  write_raw(out, config, 4);
  write_raw(out, m_.data(), m_.size());
  write_raw(out, v_.data(), v_.size());
}

void Adam::load(std::istream& in) {
  char magic[sizeof(kMagic)];
  read_raw(in, magic, sizeof(magic));
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw InputError("adam: not an optimiser state (bad magic)");
  }
  std::uint64_t size = 0, t = 0;
  read_raw(in, &size, 1);
  if (size != m_.size()) {
    throw InputError("adam: state of " + std::to_string(size) + " genes, optimiser has " +
                     std::to_string(m_.size()));
  }
  read_raw(in, &t, 1);
  double config[4];
  read_raw(in, config, 4);
  AdamConfig c{config[0], config[1], config[2], config[3]};
  check(c);
  std::vector<float> m(m_.size()), v(v_.size());
  read_raw(in, m.data(), m.size());
  read_raw(in, v.data(), v.size());
  config_ = c;
  t_ = t;
  m_.swap(m);
  v_.swap(v);
}

bool Adam::operator==(const Adam& other) const {
  return t_ == other.t_ && m_ == other.m_ && v_ == other.v_ &&
         config_.learning_rate == other.config_.learning_rate &&
         config_.beta1 == other.config_.beta1 && config_.beta2 == other.config_.beta2 &&
         config_.epsilon == other.config_.epsilon;
}

}  // namespace mixme
