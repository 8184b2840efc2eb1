#pragma once
// The emitter tests' archive: a 1-D grid over [0, cells] with one cell per unit, whose cell c
// holds the team genes_of(c) with fitness c and descriptor c + 0.5.

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "mixme/archive/archive.h"
#include "mixme/archive/grid.h"
#include "mixme/core/team.h"

namespace mixme::test_support {

// Cells 0 .. filled - 1 filled in order; genes_of(c, genes) writes cell c's team into genes
// (layout.total() of them).
inline std::unique_ptr<Archive> line_archive(
    const TeamLayout& layout, std::size_t cells, std::size_t filled,
    const std::function<void(std::size_t c, std::vector<Gene>& genes)>& genes_of) {
  auto archive = std::make_unique<Archive>(
      std::make_unique<GridTessellation>(std::vector<std::size_t>{cells}, std::vector<double>{0.0},
                                         std::vector<double>{static_cast<double>(cells)}),
      layout);
  std::vector<Gene> genes(layout.total());
  for (std::size_t c = 0; c < filled; ++c) {
    genes_of(c, genes);
    const double d = c + 0.5;
    archive->set_cell(static_cast<CellIndex>(c), static_cast<double>(c), &d, genes.data());
  }
  return archive;
}

}  // namespace mixme::test_support
