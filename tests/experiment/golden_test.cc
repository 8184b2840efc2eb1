// Golden results: every robot x method (and every benchmark task x method) runs a few
// iterations of a small configuration through train_new_run; the metrics rows (wall-clock
// column aside) and a digest of the final archive must equal the values recorded in
// tests/experiment/golden.tsv. A change that alters any result fails here and must say so:
// rerun with MIXME_GOLDEN_UPDATE=1 to rewrite the file, and commit it with the change that
// explains why results moved (and rerun whatever committed results it invalidates).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_fixtures.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

const char* const kGoldenFile = MIXME_SOURCE_DIR "/tests/experiment/golden.tsv";

// FNV-1a over raw bytes: a digest that any changed bit changes.
struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    bytes(v.data(), v.size() * sizeof(T));
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

// A unique folder for this test process (ctest -j runs tests in parallel processes).
fs::path unique_dir(const std::string& name) {
  fs::path base = fs::temp_directory_path() / "mixme_golden_XXXXXX";
  std::string templ = base.string();
  if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return fs::path(templ) / name;
}

struct Case {
  std::string target;  // robot or benchmark task name
  bool robot;
  std::string method;
  std::string partition = "";  // robots: "" = the robot's default
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* robot : {"ant", "halfcheetah", "hopper", "walker2d", "humanoid"}) {
    for (const char* method : {"single", "naive", "mixme"}) out.push_back({robot, true, method});
  }
  for (const char* method : {"single", "naive", "mixme"}) {
    out.push_back({"manyagent_swimmer", true, method, "4x2"});
    out.push_back({"manyagent_ant", true, method, "2x3"});
  }
  for (const char* task : {"sphere", "rastrigin", "arm"}) {
    for (const char* method : {"single", "naive", "mixme"}) out.push_back({task, false, method});
  }
  // The PGA-ME methods (robots only), with a small critic (pga_scale below).
  for (const char* method : {"pga-single", "pga-naive", "pga-mixme"}) {
    out.push_back({"hopper", true, method});
  }
  return out;
}

ExperimentConfig config_for(const Case& c) {
  ExperimentConfig cfg;
  cfg.method = c.method;
  cfg.seed = 7;
  cfg.iterations = 4;
  cfg.checkpoint_every = 0;
  if (c.robot) {
    cfg.env = c.target;
    cfg.partition = c.partition;
    cfg.batch_size = 12;
    cfg.episode_length = 40;
    cfg.policy_hidden = {8, 8};
    cfg.archive_cells = 32;
    cfg.archive_cvt_samples = 2000;
    cfg.threads = 2;
    if (c.method.rfind("pga-", 0) == 0) {  // pga_scale: a critic that trains in milliseconds
      cfg.variation.td3_critic_steps = 4;
      cfg.variation.td3_hidden = 16;
      cfg.variation.td3_batch = 16;
      cfg.variation.td3_buffer = 2000;
      cfg.variation.pg_steps = 2;
      cfg.variation.pg_batch = 16;
    }
  } else {
    cfg.task = c.target;
    cfg.batch_size = 64;
    cfg.iterations = 20;
    cfg.dimension = 12;
  }
  validate_config(&cfg);
  return cfg;
}

// The run's result as one line: metrics rows without wall_time, then the archive digest.
std::string run_case(const Case& c, const fs::path& dir) {
  const TrainResult r = train_new_run(config_for(c), dir.string(), {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  std::ifstream in(dir / "metrics.csv");
  std::string line;
  std::getline(in, line);  // header
  Digest metrics;
  std::string last_row;
  while (std::getline(in, line)) {
    const std::string row = test_support::row_without_time(line);
    metrics.bytes(row.data(), row.size());
    metrics.bytes("\n", 1);
    last_row = row;
  }
  const Checkpoint ck = read_checkpoint((dir / "checkpoint.h5").string());
  Digest archive;
  archive.vec(ck.filled);
  archive.vec(ck.fitness);
  archive.vec(ck.descriptors);
  archive.vec(ck.fill_order);
  archive.vec(ck.centroids);
  for (const auto& a : ck.agents) archive.vec(a);
  return metrics.hex() + "\t" + archive.hex() + "\t" + last_row;
}

std::string key(const Case& c) { return c.target + "/" + c.method; }

std::map<std::string, std::string> read_golden() {
  std::map<std::string, std::string> out;
  std::ifstream in(kGoldenFile);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    out[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return out;
}

TEST(Golden, EveryTargetAndMethodReproducesTheRecordedResults) {
  const fs::path root = unique_dir("runs");
  std::map<std::string, std::string> got;
  for (const Case& c : cases()) got[key(c)] = run_case(c, root / (c.target + "_" + c.method));
  fs::remove_all(root.parent_path());

  const char* update = std::getenv("MIXME_GOLDEN_UPDATE");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream out(kGoldenFile);
    out << "# key\tmetrics digest\tarchive digest\tlast metrics row (wall_time removed)\n"
        << "# Written by MIXME_GOLDEN_UPDATE=1 mixme_experiment_tests "
           "--gtest_filter=Golden.*; see golden_test.cc.\n";
    for (const auto& [k, v] : got) out << k << '\t' << v << '\n';
    GTEST_SKIP() << "rewrote " << kGoldenFile;
  }
  const auto golden = read_golden();
  ASSERT_FALSE(golden.empty()) << kGoldenFile << " is missing; make it with MIXME_GOLDEN_UPDATE=1";
  for (const auto& [k, v] : got) {
    const auto it = golden.find(k);
    ASSERT_NE(it, golden.end()) << k << " has no recorded result";
    EXPECT_EQ(it->second, v) << k << ": results differ from the recorded ones";
  }
  EXPECT_EQ(golden.size(), got.size());
}

}  // namespace
}  // namespace mixme
