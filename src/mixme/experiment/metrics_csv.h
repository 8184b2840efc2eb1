#pragma once
// metrics.csv: a header row, then one row per iteration, appended and flushed each
// iteration (columns in docs/FORMATS.md).

#include <cstdint>
#include <fstream>
#include <string>

#include "mixme/algorithm/iteration_metrics.h"

namespace mixme {

// The header row (no newline).
const std::string& metrics_csv_header();
// One row (no newline); wall_time is seconds since the run started.
std::string metrics_csv_row(const IterationMetrics& m, double wall_time);

class MetricsCsv {
 public:
  // Starts a new file with the header.
  static MetricsCsv create(const std::string& path);
  // Continues a run resumed at last_iteration: rows after it (written after the last
  // checkpoint) are dropped first, atomically. Throws InputError if the header differs.
  static MetricsCsv resume(const std::string& path, std::uint64_t last_iteration);

  void append(const IterationMetrics& m, double wall_time);

 private:
  explicit MetricsCsv(const std::string& path, std::ios::openmode mode);
  std::ofstream out_;
};

}  // namespace mixme
