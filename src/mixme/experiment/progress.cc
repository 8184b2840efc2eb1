#include "mixme/experiment/progress.h"

#include <cmath>
#include <cstdio>

namespace mixme {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof(buf), "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%llds", s);
  }
  return buf;
}

std::string progress_line(const IterationMetrics& m, std::uint64_t total_iterations,
                          double evals_per_second, double eta_seconds) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "iter=%llu/%llu evals/s=%.3g qd=%.6g cov=%.4f max=%.6g eta=%s",
                static_cast<unsigned long long>(m.iteration),
                static_cast<unsigned long long>(total_iterations), evals_per_second,
                m.stats.qd_score, m.stats.coverage, m.stats.max_fitness,
                format_duration(eta_seconds).c_str());
  return buf;
}

Progress::Progress(bool quiet, std::uint64_t first_iteration, std::uint64_t total_iterations,
                   std::uint64_t first_evaluations, std::function<void(const std::string&)> sink)
    : quiet_(quiet),
      first_iteration_(first_iteration),
      total_iterations_(total_iterations),
      first_evaluations_(first_evaluations),
      sink_(std::move(sink)),
      start_(Clock::now()),
      last_report_(start_) {}

void Progress::update(const IterationMetrics& m, bool force) {
  const auto now = Clock::now();
  if (!force && reported_ && now - last_report_ < std::chrono::seconds(1)) return;
  reported_ = true;
  last_report_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double evals = static_cast<double>(m.counters.evaluations - first_evaluations_);
  const double rate = elapsed > 0 ? evals / elapsed : 0.0;
  const std::uint64_t done = m.iteration >= first_iteration_ ? m.iteration - first_iteration_ : 0;
  const std::uint64_t left = total_iterations_ > m.iteration ? total_iterations_ - m.iteration : 0;
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(left)
                              : (left == 0 ? 0.0 : NAN);
  const std::string line = progress_line(m, total_iterations_, rate, eta);
  if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
  if (sink_) sink_(line);
}

}  // namespace mixme
