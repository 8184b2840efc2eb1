#pragma once
// Summary metrics of an archive (pyribs' ArchiveStats plus the raw QD score).

#include <cstddef>

namespace mixme {

struct ArchiveStats {
  std::size_t num_elites = 0;
  double coverage = 0.0;      // num_elites / num_cells
  double qd_score = 0.0;      // sum over elites of (fitness + qd_offset)
  double qd_score_raw = 0.0;  // sum over elites of fitness
  double max_fitness = 0.0;   // 0 when empty
  double mean_fitness = 0.0;  // 0 when empty
};

// Calls f(name, value) for each statistic, in the order of metrics.csv's columns: qd_score,
// qd_score_raw, coverage, max_fitness, mean_fitness (double), num_elites (std::size_t).
template <class F>
void for_each_archive_stat(const ArchiveStats& s, F&& f) {
  f("qd_score", s.qd_score);
  f("qd_score_raw", s.qd_score_raw);
  f("coverage", s.coverage);
  f("max_fitness", s.max_fitness);
  f("mean_fitness", s.mean_fitness);
  f("num_elites", s.num_elites);
}

}  // namespace mixme
