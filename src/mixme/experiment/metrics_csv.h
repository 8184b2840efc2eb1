#pragma once
// metrics.csv: a header row, then one row per iteration, appended each iteration (columns in
// docs/FORMATS.md). The rows written so far are also kept in memory: every checkpoint stores
// them, so a resume can check the file against the checkpoint and rebuild missing rows.

#include <cstdint>
#include <string>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"

namespace mixme {

// The operators with columns in a metrics.csv written before the operator table: the
// paper's three (reported_operators of the default proportions).
const std::vector<Operator>& legacy_metrics_operators();

// The header row (no newline): the fixed columns, then emitted_<name> for each of
// `operators`, then added_<name> for each, then added_total. With the legacy operators this
// is the header of every run folder written before Gaussian mutation and SBX existed.
std::string metrics_csv_header(const std::vector<Operator>& operators);
// metrics_csv_header(legacy_metrics_operators()), built once.
const std::string& metrics_csv_header();
// One row (no newline) with the columns of metrics_csv_header(operators); wall_time is
// seconds since the run started.
std::string metrics_csv_row(const IterationMetrics& m, double wall_time,
                            const std::vector<Operator>& operators = legacy_metrics_operators());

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
// operators: the run's metrics columns (metrics_operators(config), experiment.h).
MetricsRepair check_metrics_for_resume(
    const std::string& path, std::uint64_t last_iteration, const std::string& history,
    const std::vector<Operator>& operators = legacy_metrics_operators());

class MetricsCsv {
 public:
  // Starts a new file with the header of `operators` (the columns of every row after).
  static MetricsCsv create(const std::string& path,
                           const std::vector<Operator>& operators = legacy_metrics_operators());
  // Replaces the file atomically with the header and repair.rows, then appends to it.
  static MetricsCsv resume(const std::string& path, const MetricsRepair& repair,
                           const std::vector<Operator>& operators = legacy_metrics_operators());
  // check_metrics_for_resume(path, last_iteration, "") then resume().
  static MetricsCsv resume(const std::string& path, std::uint64_t last_iteration,
                           const std::vector<Operator>& operators = legacy_metrics_operators());
  // Appends to an existing file that already holds the header and rows.
  static MetricsCsv append_to(const std::string& path, std::string rows,
                              const std::vector<Operator>& operators = legacy_metrics_operators());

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
  MetricsCsv(std::string path, std::string rows, std::vector<Operator> operators);
  std::string path_;
  std::vector<Operator> operators_;  // the operator columns of every row
  int fd_ = -1;
  std::string rows_;
  std::uint64_t file_size_ = 0;  // bytes of whole rows (and header) in the file
};

}  // namespace mixme
