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

}  // namespace mixme
