#include "mixme/experiment/metrics_csv.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {
namespace {

std::string num(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, ptr);
}

}  // namespace

const std::string& metrics_csv_header() {
  static const std::string header =
      "iteration,evaluations,env_steps,wall_time,qd_score,qd_score_raw,coverage,max_fitness,"
      "mean_fitness,num_elites,emitted_mutation,emitted_isoline,emitted_crossover,"
      "added_mutation,added_isoline,added_crossover,added_total";
  return header;
}

std::string metrics_csv_row(const IterationMetrics& m, double wall_time) {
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
  for (auto e : m.emitted) add(std::to_string(e));
  for (auto a : m.added) add(std::to_string(a));
  add(std::to_string(m.added_total));
  return row;
}

MetricsCsv::MetricsCsv(const std::string& path, std::ios::openmode mode) : out_(path, mode) {
  if (!out_) throw std::runtime_error("cannot open '" + path + "' for writing");
}

MetricsCsv MetricsCsv::create(const std::string& path) {
  MetricsCsv csv(path, std::ios::trunc);
  csv.out_ << metrics_csv_header() << '\n';
  csv.out_.flush();
  return csv;
}

MetricsCsv MetricsCsv::resume(const std::string& path, std::uint64_t last_iteration) {
  std::ifstream in(path);
  if (!in) throw InputError("'" + path + "' is missing; cannot resume its metrics");
  std::string line;
  std::getline(in, line);
  if (line != metrics_csv_header()) {
    throw InputError("'" + path + "' does not start with the metrics.csv header");
  }
  std::string kept = line + '\n';
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::uint64_t iteration = 0;
    auto [ptr, ec] = std::from_chars(line.data(), line.data() + line.size(), iteration);
    if (ec != std::errc() || *ptr != ',') break;  // a torn last line
    if (iteration > last_iteration) break;
    kept += line + '\n';
  }
  in.close();
  write_file_atomically(path, kept);
  return MetricsCsv(path, std::ios::app);
}

void MetricsCsv::append(const IterationMetrics& m, double wall_time) {
  out_ << metrics_csv_row(m, wall_time) << '\n';
  out_.flush();
}

}  // namespace mixme
