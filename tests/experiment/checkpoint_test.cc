#include "mixme/experiment/checkpoint.h"

#include <H5Cpp.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/archive/grid.h"
#include "mixme/core/error.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return test_support::fresh_subdir("ckpt", name, true);
}

std::unique_ptr<Archive> make_archive() {
  auto grid = std::make_unique<GridTessellation>(std::vector<std::size_t>{4, 5},
                                                 std::vector<double>{0.0, -1.0},
                                                 std::vector<double>{1.0, 1.0});
  return std::make_unique<Archive>(std::move(grid), TeamLayout({3, 2}));
}

// Fills cells in a scrambled order with values that are not round in binary.
void fill(Archive* archive) {
  Rng rng = Rng::stream(7, Purpose::kTask, 0, 0);
  for (CellIndex c : {13, 2, 19, 0, 7}) {
    const double d[2] = {rng.uniform(), rng.uniform(-1, 1)};
    Gene genes[5];
    for (auto& g : genes) g = static_cast<Gene>(rng.normal());
    archive->set_cell(c, rng.normal() * 1e3, d, genes);
  }
}

Checkpoint make_checkpoint(const Archive& archive) {
  Checkpoint ckpt;
  ckpt.config_yaml = "task: sphere\nseed: 3\n";
  ckpt.iteration = 42;
  ckpt.seed = 3;
  ckpt.counters = {12345, 678910};
  ckpt.wall_time = 1.0 / 7.0;
  ckpt.qd_offset = 0.9 * 300;
  capture_archive(archive, &ckpt);
  return ckpt;
}

TEST(CheckpointTest, WriteReadRestoreIsExact) {
  const fs::path dir = fresh_dir("roundtrip");
  auto archive = make_archive();
  fill(archive.get());
  const Checkpoint ckpt = make_checkpoint(*archive);
  const std::string path = (dir / "checkpoint.h5").string();
  write_checkpoint(path, ckpt);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const Checkpoint back = read_checkpoint(path);
  EXPECT_EQ(back.config_yaml, ckpt.config_yaml);
  EXPECT_EQ(back.iteration, 42u);
  EXPECT_EQ(back.seed, 3u);
  EXPECT_EQ(back.counters.evaluations, 12345u);
  EXPECT_EQ(back.counters.env_steps, 678910u);
  EXPECT_EQ(back.wall_time, ckpt.wall_time);
  EXPECT_EQ(back.qd_offset, ckpt.qd_offset);
  EXPECT_EQ(back.archive_type, "grid");
  EXPECT_EQ(back.centroids, ckpt.centroids);
  EXPECT_EQ(back.filled, ckpt.filled);
  EXPECT_EQ(back.fill_order, ckpt.fill_order);
  EXPECT_EQ(back.agent_sizes, ckpt.agent_sizes);
  EXPECT_EQ(back.agents, ckpt.agents);
  ASSERT_EQ(back.fitness.size(), ckpt.fitness.size());
  EXPECT_EQ(0, std::memcmp(back.fitness.data(), ckpt.fitness.data(),
                           back.fitness.size() * sizeof(double)));  // NaNs included
  EXPECT_EQ(0, std::memcmp(back.descriptors.data(), ckpt.descriptors.data(),
                           back.descriptors.size() * sizeof(double)));

  auto restored = make_archive();
  restore_archive(back, restored.get());
  EXPECT_EQ(restored->filled_cells(), archive->filled_cells());  // insertion order kept
  for (CellIndex c : archive->filled_cells()) {
    EXPECT_EQ(restored->fitness(c), archive->fitness(c));
    EXPECT_EQ(0, std::memcmp(restored->team(c), archive->team(c), 5 * sizeof(Gene)));
    EXPECT_EQ(0, std::memcmp(restored->descriptor(c), archive->descriptor(c), 2 * sizeof(double)));
  }
}

TEST(CheckpointTest, EmptyArchiveRoundTrips) {
  const fs::path dir = fresh_dir("empty");
  auto archive = make_archive();
  const std::string path = (dir / "c.h5").string();
  write_checkpoint(path, make_checkpoint(*archive));
  auto restored = make_archive();
  restore_archive(read_checkpoint(path), restored.get());
  EXPECT_EQ(restored->num_filled(), 0u);
}

// The InputError message of reading the checkpoint at path.
std::string read_error(const std::string& path) {
  return test_support::error_of([&] { read_checkpoint(path); });
}

TEST(CheckpointTest, MissingTruncatedAndForeignFilesAreClearErrors) {
  const fs::path dir = fresh_dir("bad");
  EXPECT_THAT(read_error((dir / "nope.h5").string()), HasSubstr("does not exist"));

  auto archive = make_archive();
  fill(archive.get());
  const std::string good = (dir / "good.h5").string();
  write_checkpoint(good, make_checkpoint(*archive));
  const auto size = fs::file_size(good);
  for (double fraction : {0.9, 0.5, 0.1}) {
    const std::string cut = (dir / "cut.h5").string();
    fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, static_cast<std::uintmax_t>(size * fraction));
    EXPECT_THAT(read_error(cut), HasSubstr("cut.h5")) << fraction;
  }

  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not hdf5 at all";
  EXPECT_THAT(read_error(text), HasSubstr("not an HDF5 file"));

  const std::string foreign = (dir / "foreign.h5").string();
  {
    H5::H5File f(foreign, H5F_ACC_TRUNC);
    const hsize_t n = 3;
    f.createDataSet("x", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n));
  }
  EXPECT_THAT(read_error(foreign), HasSubstr("not a Mix-ME checkpoint"));
}

TEST(CheckpointTest, RestoreRejectsADifferentArchive) {
  auto archive = make_archive();
  fill(archive.get());
  const Checkpoint ckpt = make_checkpoint(*archive);
  auto grid = std::make_unique<GridTessellation>(std::vector<std::size_t>{5, 4},
                                                 std::vector<double>{0.0, -1.0},
                                                 std::vector<double>{1.0, 1.0});
  Archive other(std::move(grid), TeamLayout({3, 2}));
  EXPECT_THROW(restore_archive(ckpt, &other), InputError);
  auto same_grid = std::make_unique<GridTessellation>(std::vector<std::size_t>{4, 5},
                                                      std::vector<double>{0.0, -1.0},
                                                      std::vector<double>{1.0, 1.0});
  Archive other_layout(std::move(same_grid), TeamLayout({2, 3}));
  EXPECT_THROW(restore_archive(ckpt, &other_layout), InputError);
}

}  // namespace
}  // namespace mixme
