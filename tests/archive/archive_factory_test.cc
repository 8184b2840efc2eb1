#include "mixme/archive/archive_factory.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "mixme/archive/grid.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

ArchiveConfig base_config(const std::string& type) {
  ArchiveConfig c;
  c.type = type;
  c.cells = 64;
  c.low = {0.0};
  c.high = {1.0};
  c.cvt_samples = 2000;
  c.use_cache = false;
  return c;
}

// The message of the InputError make_tessellation throws, or "" if none.
std::string error_of(const ArchiveConfig& config, std::size_t dim) {
  try {
    make_tessellation(config, dim);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArchiveFactoryTest, ValidationErrorsNameTheField) {
  auto c = base_config("voronoi");
  std::string message = error_of(c, 2);
  EXPECT_NE(message.find("archive.type"), std::string::npos) << message;
  EXPECT_NE(message.find("grid, cvt"), std::string::npos) << message;

  c = base_config("cvt");
  c.cells = 0;
  EXPECT_NE(error_of(c, 2).find("archive.cells"), std::string::npos);

  c = base_config("grid");
  c.grid_shape = {4, 4, 4};
  EXPECT_NE(error_of(c, 2).find("archive.grid_shape"), std::string::npos);
  c.grid_shape = {4, 0};
  EXPECT_NE(error_of(c, 2).find("archive.grid_shape"), std::string::npos);

  c = base_config("cvt");
  c.low = {0.0, 0.0, 0.0};
  EXPECT_NE(error_of(c, 2).find("archive.low"), std::string::npos);
  c.low = {};
  EXPECT_NE(error_of(c, 2).find("archive.low"), std::string::npos);
  c.low = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_NE(error_of(c, 2).find("archive.low"), std::string::npos);

  c = base_config("cvt");
  c.high = {1.0, std::numeric_limits<double>::infinity()};
  EXPECT_NE(error_of(c, 2).find("archive.high"), std::string::npos);
  c.high = {0.0};
  message = error_of(c, 2);
  EXPECT_NE(message.find("archive.low must be < archive.high"), std::string::npos) << message;

  c = base_config("cvt");
  c.cvt_samples = 10;
  EXPECT_NE(error_of(c, 2).find("archive.cvt_samples"), std::string::npos);
  c.type = "grid";  // samples do not matter for a grid
  EXPECT_EQ(error_of(c, 2), "");
}

TEST(ArchiveFactoryTest, GridShapeDefaultsFromCellsAndBoundsBroadcast) {
  auto c = base_config("grid");
  c.cells = 1000;
  auto t = make_tessellation(c, 3);
  ASSERT_EQ(t->type(), "grid");
  const auto& grid = dynamic_cast<const GridTessellation&>(*t);
  EXPECT_EQ(grid.shape(), (std::vector<std::size_t>{10, 10, 10}));
  EXPECT_EQ(grid.low(), (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(grid.high(), (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(t->num_cells(), 1000u);

  c.grid_shape = {3, 5};
  c.low = {-1.0, 0.0};
  c.high = {1.0, 2.0};
  t = make_tessellation(c, 2);
  EXPECT_EQ(t->num_cells(), 15u);
  EXPECT_EQ(resolve_archive_config(c, 2).cells, 15u);
}

TEST(ArchiveFactoryTest, CvtIsDeterministicInTheCentroidSeed) {
  auto c = base_config("cvt");
  c.low = {0.0};
  c.high = {1.0};
  const auto a = make_tessellation(c, 2);
  const auto b = make_tessellation(c, 2);
  c.centroid_seed = 1;
  const auto other = make_tessellation(c, 2);
  EXPECT_EQ(a->type(), "cvt");
  EXPECT_EQ(a->num_cells(), 64u);
  EXPECT_EQ(a->dim(), 2u);
  EXPECT_EQ(a->centroids(), b->centroids());
  EXPECT_NE(a->centroids(), other->centroids());
}

TEST(ArchiveFactoryTest, RestoreFromCentroids) {
  auto cvt_config = base_config("cvt");
  const auto original = make_tessellation(cvt_config, 2);
  const auto restored = tessellation_from_centroids(cvt_config, 2, original->centroids());
  Rng rng = Rng::stream(1, Purpose::kTask);
  std::vector<double> queries(2 * 3000);
  for (double& q : queries) q = rng.uniform(-0.1, 1.1);
  std::vector<CellIndex> a(3000), b(3000);
  original->cells_of(queries.data(), 3000, a.data());
  restored->cells_of(queries.data(), 3000, b.data());
  EXPECT_EQ(a, b);
  EXPECT_THROW(tessellation_from_centroids(cvt_config, 2, std::vector<double>(10, 0.5)),
               InputError);

  auto grid_config = base_config("grid");
  grid_config.grid_shape = {4, 2};
  const auto grid = make_tessellation(grid_config, 2);
  EXPECT_EQ(tessellation_from_centroids(grid_config, 2, grid->centroids())->centroids(),
            grid->centroids());
  auto moved = grid->centroids();
  moved[0] += 0.01;
  EXPECT_THROW(tessellation_from_centroids(grid_config, 2, moved), InputError);
}

}  // namespace
}  // namespace mixme
