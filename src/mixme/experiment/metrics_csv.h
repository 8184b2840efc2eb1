#pragma once
// metrics.csv: a header row, then one row per iteration, appended each iteration (columns in
// docs/FORMATS.md). The rows written so far are also kept in memory: every checkpoint stores
// them, so a resume can check the file against the checkpoint and rebuild missing rows.

#include <cstdint>
#include <string>

#include "mixme/algorithm/iteration_metrics.h"

namespace mixme {

// The header row (no newline).
const std::string& metrics_csv_header();
// One row (no newline); wall_time is seconds since the run started.
std::string metrics_csv_row(const IterationMetrics& m, double wall_time);

// What a resume makes of metrics.csv: the rows 0..last_iteration to keep, and a note for
// the log when it had to repair the file ("" when only rows after the checkpoint went).
struct MetricsRepair {
  std::string rows;  // "row\n" per iteration 0..last_iteration
  std::string note;
};

// Checks the metrics.csv at path against a checkpoint at last_iteration. history holds the
// checkpoint's rows 0..last_iteration ("" for a checkpoint written before they were stored).
// With a history: a file that agrees with it, row for row as far as both go, is repaired
// (missing or torn rows rebuilt, rows after the checkpoint dropped); a missing file is
// rebuilt. Throws InputError, changing nothing, for a file whose header or any row differs
// from the history, and (no history) for a missing file or one without every row
// 0..last_iteration.
MetricsRepair check_metrics_for_resume(const std::string& path, std::uint64_t last_iteration,
                                       const std::string& history);

class MetricsCsv {
 public:
  // Starts a new file with the header.
  static MetricsCsv create(const std::string& path);
  // Replaces the file atomically with the header and repair.rows, then appends to it.
  static MetricsCsv resume(const std::string& path, const MetricsRepair& repair);
  // check_metrics_for_resume(path, last_iteration, "") then resume().
  static MetricsCsv resume(const std::string& path, std::uint64_t last_iteration);
  // Appends to an existing file that already holds the header and rows.
  static MetricsCsv append_to(const std::string& path, std::string rows);

  MetricsCsv(MetricsCsv&& other) noexcept;
  MetricsCsv& operator=(MetricsCsv&&) = delete;
  MetricsCsv(const MetricsCsv&) = delete;
  ~MetricsCsv();

  // Appends one row. On a failed write the file is cut back to its last whole row and
  // std::runtime_error names the file and the reason.
  void append(const IterationMetrics& m, double wall_time);
  // Every row of the run so far ("row\n" each, no header): the checkpoint's record.
  const std::string& rows() const { return rows_; }

 private:
  MetricsCsv(std::string path, std::string rows);
  std::string path_;
  int fd_ = -1;
  std::string rows_;
  std::uint64_t file_size_ = 0;  // bytes of whole rows (and header) in the file
};

}  // namespace mixme
