#pragma once
// A regular grid over a box: shape[i] bins along descriptor dimension i, row-major cell index
// (the last dimension varies fastest).

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/archive/tessellation.h"

namespace mixme {

class GridTessellation : public Tessellation {
 public:
  // shape, low, high have one entry per dimension; shape[i] > 0, low[i] < high[i], finite.
  // Throws std::invalid_argument otherwise (user input is validated by make_tessellation).
  GridTessellation(std::vector<std::size_t> shape, std::vector<double> low,
                   std::vector<double> high);

  std::string type() const override { return "grid"; }
  std::size_t num_cells() const override { return num_cells_; }
  std::size_t dim() const override { return shape_.size(); }
  // Bin i along a dimension is floor((d - low) / (high - low) * n), clamped to [0, n - 1].
  void cells_of(const double* descriptors, std::size_t n, CellIndex* cells) const override;
  // Cell centres.
  const std::vector<double>& centroids() const override { return centroids_; }

  const std::vector<std::size_t>& shape() const { return shape_; }
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }

 private:
  std::vector<std::size_t> shape_;
  std::vector<double> low_, high_;
  std::size_t num_cells_ = 0;
  std::vector<double> centroids_;
};

}  // namespace mixme
