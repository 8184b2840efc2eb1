#include "mixme/archive/grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mixme {

GridTessellation::GridTessellation(std::vector<std::size_t> shape, std::vector<double> low,
                                   std::vector<double> high)
    : shape_(std::move(shape)), low_(std::move(low)), high_(std::move(high)) {
  const std::size_t dim = shape_.size();
  if (dim == 0 || low_.size() != dim || high_.size() != dim) {
    throw std::invalid_argument("GridTessellation: shape, low and high need one entry per dim");
  }
  num_cells_ = 1;
  for (std::size_t i = 0; i < dim; ++i) {
    if (shape_[i] == 0) throw std::invalid_argument("GridTessellation: empty dimension");
    if (!(std::isfinite(low_[i]) && std::isfinite(high_[i]) && low_[i] < high_[i])) {
      throw std::invalid_argument("GridTessellation: need finite low < high");
    }
    if (num_cells_ >
        static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) / shape_[i]) {
      throw std::invalid_argument("GridTessellation: too many cells");
    }
    num_cells_ *= shape_[i];
  }
  centroids_.resize(num_cells_ * dim);
  for (std::size_t c = 0; c < num_cells_; ++c) {
    std::size_t rest = c;
    for (std::size_t i = dim; i-- > 0;) {
      const std::size_t bin = rest % shape_[i];
      rest /= shape_[i];
      const double width = (high_[i] - low_[i]) / static_cast<double>(shape_[i]);
      centroids_[c * dim + i] = low_[i] + (static_cast<double>(bin) + 0.5) * width;
    }
  }
}

void GridTessellation::cells_of(const double* descriptors, std::size_t n, CellIndex* cells) const {
  const std::size_t dim = shape_.size();
  for (std::size_t b = 0; b < n; ++b) {
    const double* d = descriptors + b * dim;
    CellIndex cell = 0;
    for (std::size_t i = 0; i < dim; ++i) {
      if (!std::isfinite(d[i])) {
        cell = -1;
        break;
      }
      const double bins = static_cast<double>(shape_[i]);
      const double position = std::floor((d[i] - low_[i]) / (high_[i] - low_[i]) * bins);
      // Clamp in double first: a far-away descriptor would overflow the integer conversion.
      const double clamped = position < 0.0 ? 0.0 : (position > bins - 1.0 ? bins - 1.0 : position);
      cell = cell * static_cast<CellIndex>(shape_[i]) + static_cast<CellIndex>(clamped);
    }
    cells[b] = cell;
  }
}

}  // namespace mixme
