#pragma once
// The one-line progress report of a training run (libcmaes style):
//   iter=12/1000 evals/s=3.10e+03 qd=1.234e+05 cov=0.412 max=812.3 eta=4m05s

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "mixme/algorithm/iteration_metrics.h"

namespace mixme {

// "1h02m", "4m05s", "12s".
std::string format_duration(double seconds);
std::string progress_line(const IterationMetrics& m, std::uint64_t total_iterations,
                          double evals_per_second, double eta_seconds);

class Progress {
 public:
  // sink receives every line reported (e.g. the run's log); lines also go to stderr unless
  // quiet. first_iteration is where this session started (resume).
  Progress(bool quiet, std::uint64_t first_iteration, std::uint64_t total_iterations,
           std::uint64_t first_evaluations, std::function<void(const std::string&)> sink);
  // After each iteration; reports at most once per second unless force (first / last).
  void update(const IterationMetrics& m, bool force = false);

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_;
  std::uint64_t first_iteration_;
  std::uint64_t total_iterations_;
  std::uint64_t first_evaluations_;
  std::function<void(const std::string&)> sink_;
  Clock::time_point start_;
  Clock::time_point last_report_;
  bool reported_ = false;
};

}  // namespace mixme
