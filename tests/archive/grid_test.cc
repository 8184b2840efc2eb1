#include "mixme/archive/grid.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace mixme {
namespace {

CellIndex cell_of(const GridTessellation& grid, std::vector<double> d) {
  CellIndex c;
  grid.cells_of(d.data(), 1, &c);
  return c;
}

TEST(GridTessellationTest, RowMajorIndexing) {
  // 4 bins over [0, 2) along dim 0, 3 bins over [-1, 2) along dim 1.
  const GridTessellation grid({4, 3}, {0.0, -1.0}, {2.0, 2.0});
  EXPECT_EQ(grid.type(), "grid");
  EXPECT_EQ(grid.num_cells(), 12u);
  EXPECT_EQ(grid.dim(), 2u);
  EXPECT_EQ(cell_of(grid, {0.1, -0.9}), 0);
  EXPECT_EQ(cell_of(grid, {0.1, 0.5}), 1);
  EXPECT_EQ(cell_of(grid, {0.6, -0.9}), 3);
  EXPECT_EQ(cell_of(grid, {1.9, 1.9}), 11);
}

TEST(GridTessellationTest, EdgesAndOutsideBounds) {
  const GridTessellation grid({4}, {0.0}, {1.0});
  EXPECT_EQ(cell_of(grid, {0.0}), 0);   // low edge is inside the first bin
  EXPECT_EQ(cell_of(grid, {0.25}), 1);  // an inner edge belongs to the upper bin
  EXPECT_EQ(cell_of(grid, {0.2499}), 0);
  EXPECT_EQ(cell_of(grid, {1.0}), 3);    // high edge clamps to the last bin
  EXPECT_EQ(cell_of(grid, {-0.01}), 0);  // below: nearest cell
  EXPECT_EQ(cell_of(grid, {1e300}), 3);  // far above: no integer overflow
  EXPECT_EQ(cell_of(grid, {-1e300}), 0);
  EXPECT_EQ(cell_of(grid, {std::numeric_limits<double>::quiet_NaN()}), -1);
  EXPECT_EQ(cell_of(grid, {std::numeric_limits<double>::infinity()}), -1);
}

TEST(GridTessellationTest, NonFiniteInAnyDimensionGivesMinusOne) {
  const GridTessellation grid({2, 2}, {0.0, 0.0}, {1.0, 1.0});
  EXPECT_EQ(cell_of(grid, {0.5, std::numeric_limits<double>::quiet_NaN()}), -1);
  EXPECT_EQ(cell_of(grid, {-std::numeric_limits<double>::infinity(), 0.5}), -1);
}

TEST(GridTessellationTest, CentroidsAreCellCentresAndMapBack) {
  const GridTessellation grid({2, 3}, {0.0, 0.0}, {1.0, 3.0});
  const auto& centres = grid.centroids();
  ASSERT_EQ(centres.size(), 12u);
  EXPECT_DOUBLE_EQ(centres[0], 0.25);
  EXPECT_DOUBLE_EQ(centres[1], 0.5);
  EXPECT_DOUBLE_EQ(centres[2 * 5], 0.75);  // cell 5 = (1, 2)
  EXPECT_DOUBLE_EQ(centres[2 * 5 + 1], 2.5);
  std::vector<CellIndex> cells(6);
  grid.cells_of(centres.data(), 6, cells.data());
  for (CellIndex c = 0; c < 6; ++c) EXPECT_EQ(cells[c], c);
}

TEST(GridTessellationTest, RejectsBadGeometry) {
  EXPECT_THROW(GridTessellation({0}, {0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(GridTessellation({2}, {1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(GridTessellation({2, 2}, {0.0}, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace mixme
