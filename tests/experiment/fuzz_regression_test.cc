// Replays every fuzz seed (fuzz/corpus/<reader>) and every input a fuzzer once crashed on
// (fuzz/regressions/<reader>) through the fuzz targets, so a fixed crash stays fixed in every
// build, sanitized or not. Each input must be read or refused with InputError only.
// fuzz/known/<reader> holds inputs found but not fixed yet (docs/RELIABILITY.md); their test
// is disabled until the fix lands (run it with --gtest_also_run_disabled_tests).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "../../fuzz/fuzz_targets.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_of(const std::string& reader,
                                std::vector<const char*> kinds = {"corpus", "regressions"}) {
  std::vector<fs::path> files;
  for (const char* kind : kinds) {
    const fs::path dir = fs::path(MIXME_SOURCE_DIR) / "fuzz" / kind / reader;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
  }
  return files;
}

void replay(const std::string& reader, void (*target)(const std::uint8_t*, std::size_t)) {
  const auto files = inputs_of(reader);
  ASSERT_FALSE(files.empty()) << "no fuzz inputs for " << reader;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(target(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()))
        << file;
  }
}

// Runs the target on data in a child process; true if it returned within seconds.
bool finishes_within(void (*target)(const std::uint8_t*, std::size_t), const std::string& data,
                     int seconds) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      target(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// Damaged checkpoint.h5 files on which HDF5 1.10.8, reading a variable-length string
// attribute (H5Aread -> H5HG_read, the global heap), loops forever or dereferences a wild
// pointer (fuzz/regressions/checkpoint/hdf5_global_heap_*.h5, once fuzz/known): damaged
// version 2 files, which carry no digest. An unsealed file is now read first in a child with
// a time limit, so each is refused with InputError in a bounded time, in this process too.
TEST(FuzzRegression, DamagedUnsealedCheckpointsAreContained) {
  ::setenv("MIXME_CHECKPOINT_PROBE_SECONDS", "2", 1);
  int seen = 0;
  for (const fs::path& file : inputs_of("checkpoint", {"regressions"})) {
    if (file.filename().string().rfind("hdf5_global_heap", 0) != 0) continue;
    ++seen;
    std::ifstream in(file, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(finishes_within(fuzz::checkpoint_target, data, 20)) << file;
    // Here, in this process: refused, no crash or hang.
    fuzz::checkpoint_target(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
  EXPECT_EQ(seen, 2);
}

TEST(FuzzRegression, ConfigReader) { replay("config", fuzz::config_target); }
TEST(FuzzRegression, CheckpointReader) {
  ::setenv("MIXME_CHECKPOINT_PROBE_SECONDS", "2", 1);
  replay("checkpoint", fuzz::checkpoint_target);
}
TEST(FuzzRegression, MetricsReader) { replay("metrics", fuzz::metrics_target); }

}  // namespace
}  // namespace mixme
