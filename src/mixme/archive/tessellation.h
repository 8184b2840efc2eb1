#pragma once
// Maps a descriptor to an archive cell. Grid and CVT implement it.

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/core/types.h"

namespace mixme {

class Tessellation {
 public:
  virtual ~Tessellation() = default;
  virtual std::string type() const = 0;  // "grid" or "cvt"
  virtual std::size_t num_cells() const = 0;
  virtual std::size_t dim() const = 0;
  // Cell of each of n descriptors (row-major n x dim); -1 for a non-finite descriptor.
  // Descriptors outside the bounds map to the nearest cell.
  virtual void cells_of(const double* descriptors, std::size_t n, CellIndex* cells) const = 0;
  // Centre of every cell, row-major num_cells x dim (for CVT: the centroids).
  virtual const std::vector<double>& centroids() const = 0;
};

}  // namespace mixme
