#include "mixme/experiment/metrics_csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {
namespace {

std::string num(double v) { return shortest_text(v); }

// The complete lines of text (a last line without '\n' is torn and left out).
std::vector<std::string> whole_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

// The iteration a row starts with, or -1 if it does not start with one.
long long row_iteration(const std::string& row) {
  std::uint64_t iteration = 0;
  auto [ptr, ec] = std::from_chars(row.data(), row.data() + row.size(), iteration);
  if (ec != std::errc() || ptr == row.data() + row.size() || *ptr != ',') return -1;
  return static_cast<long long>(iteration);
}

}  // namespace

const std::vector<Operator>& legacy_metrics_operators() {
  static const std::vector<Operator> ops = reported_operators(Proportions{});
  return ops;
}

std::string metrics_csv_header(const std::vector<Operator>& operators) {
  std::string header =
      "iteration,evaluations,env_steps,wall_time,qd_score,qd_score_raw,coverage,max_fitness,"
      "mean_fitness,num_elites";
  for (Operator op : operators) header += std::string(",emitted_") + operator_name(op);
  for (Operator op : operators) header += std::string(",added_") + operator_name(op);
  return header + ",added_total";
}

const std::string& metrics_csv_header() {
  static const std::string header = metrics_csv_header(legacy_metrics_operators());
  return header;
}

std::string metrics_csv_row(const IterationMetrics& m, double wall_time,
                            const std::vector<Operator>& operators) {
  std::string row;
  auto add = [&row](const std::string& field) {
    if (!row.empty()) row += ',';
    row += field;
  };
  add(std::to_string(m.iteration));
  add(std::to_string(m.counters.evaluations));
  add(std::to_string(m.counters.env_steps));
  char wall[32];
  std::snprintf(wall, sizeof(wall), "%.3f", wall_time);
  add(wall);
  add(num(m.stats.qd_score));
  add(num(m.stats.qd_score_raw));
  add(num(m.stats.coverage));
  add(num(m.stats.max_fitness));
  add(num(m.stats.mean_fitness));
  add(std::to_string(m.stats.num_elites));
  for (Operator op : operators) add(std::to_string(m.emitted[op]));
  for (Operator op : operators) add(std::to_string(m.added[op]));
  add(std::to_string(m.added_total));
  return row;
}

MetricsRepair check_metrics_for_resume(const std::string& path, std::uint64_t last_iteration,
                                       const std::string& history,
                                       const std::vector<Operator>& operators) {
  const std::string it_k = std::to_string(last_iteration);
  const std::uint64_t wanted = last_iteration + 1;
  MetricsRepair repair;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (history.empty()) {
      throw InputError("'" + path +
                       "' is missing and this checkpoint (written before checkpoints kept the "
                       "metrics history) cannot rebuild it; restore it from a backup");
    }
    repair.rows = history;
    repair.note = "metrics.csv was missing; rebuilt rows 0.." + it_k + " from the checkpoint";
    return repair;
  }
  const std::vector<std::string> lines = whole_lines(read_own_file_or_empty(path));
  if (lines.empty() || lines[0] != metrics_csv_header(operators)) {
    throw InputError("'" + path +
                     "' does not start with the metrics.csv header; nothing was changed. If it "
                     "is not this run's, move it away and resume again" +
                     std::string(history.empty() ? "" : " to rebuild it from the checkpoint"));
  }
  const std::size_t file_rows = lines.size() - 1;
  if (!history.empty()) {
    const std::vector<std::string> kept = whole_lines(history);
    const std::size_t common = std::min<std::size_t>(file_rows, kept.size());
    for (std::size_t i = 0; i < common; ++i) {
      if (lines[i + 1] != kept[i]) {
        throw InputError("'" + path + "' row " + std::to_string(i + 1) + " (iteration " +
                         std::to_string(i) +
                         ") differs from the checkpoint's record of it: the file belongs to "
                         "another run or was edited; nothing was changed. Move it away (e.g. "
                         "to metrics.csv.bad) and resume again to rebuild it from the "
                         "checkpoint");
      }
    }
    repair.rows = history;
    if (file_rows < kept.size()) {
      repair.note = "metrics.csv had " + std::to_string(file_rows) + " of " +
                    std::to_string(kept.size()) + " rows up to iteration " + it_k +
                    "; rebuilt rows " + std::to_string(file_rows) + ".." + it_k +
                    " from the checkpoint";
    }
    return repair;
  }
  // No history: the file must hold every row 0..last_iteration itself.
  for (std::uint64_t i = 0; i < wanted; ++i) {
    if (i >= file_rows || row_iteration(lines[i + 1]) != static_cast<long long>(i)) {
      const std::string found = i >= file_rows ? "ends after " + std::to_string(i) + " rows"
                                               : "has '" + lines[i + 1].substr(0, 20) +
                                                     "...' as row " + std::to_string(i + 1);
      throw InputError("'" + path + "' " + found + " but the checkpoint is at iteration " + it_k +
                       ": rows are missing and this checkpoint (written before "
                       "checkpoints kept the metrics history) cannot rebuild them; nothing "
                       "was changed. Restore metrics.csv from a backup, or start a new run");
    }
    repair.rows += lines[i + 1] + '\n';
  }
  return repair;
}

MetricsCsv::MetricsCsv(std::string path, std::string rows, std::vector<Operator> operators)
    : path_(std::move(path)), operators_(std::move(operators)), rows_(std::move(rows)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open '" + path_ + "' for writing: " + std::strerror(errno));
  }
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  file_size_ = end < 0 ? 0 : static_cast<std::uint64_t>(end);
}

MetricsCsv::MetricsCsv(MetricsCsv&& other) noexcept
    : path_(std::move(other.path_)),
      operators_(std::move(other.operators_)),
      fd_(other.fd_),
      rows_(std::move(other.rows_)),
      file_size_(other.file_size_) {
  other.fd_ = -1;
}

MetricsCsv::~MetricsCsv() {
  if (fd_ >= 0) ::close(fd_);
}

MetricsCsv MetricsCsv::create(const std::string& path, const std::vector<Operator>& operators) {
  write_file_atomically(path, metrics_csv_header(operators) + '\n');
  return MetricsCsv(path, "", operators);
}

MetricsCsv MetricsCsv::resume(const std::string& path, const MetricsRepair& repair,
                              const std::vector<Operator>& operators) {
  write_file_atomically(path, metrics_csv_header(operators) + '\n' + repair.rows);
  return MetricsCsv(path, repair.rows, operators);
}

MetricsCsv MetricsCsv::resume(const std::string& path, std::uint64_t last_iteration,
                              const std::vector<Operator>& operators) {
  return resume(path, check_metrics_for_resume(path, last_iteration, "", operators), operators);
}

MetricsCsv MetricsCsv::append_to(const std::string& path, std::string rows,
                                 const std::vector<Operator>& operators) {
  return MetricsCsv(path, std::move(rows), operators);
}

void MetricsCsv::append(const IterationMetrics& m, double wall_time) {
  const std::string row = metrics_csv_row(m, wall_time, operators_) + '\n';
  try {
    write_all(fd_, row, "'" + path_ + "'");
  } catch (...) {
    // Leave no torn row behind (best effort; a resume also drops one).
    [[maybe_unused]] const int rc = ::ftruncate(fd_, static_cast<off_t>(file_size_));
    throw;
  }
  file_size_ += row.size();
  rows_ += row;
}

}  // namespace mixme
