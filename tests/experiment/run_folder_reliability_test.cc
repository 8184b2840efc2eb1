// The run folder's promises (docs/RELIABILITY.md, "The run folder"): identity, locking,
// metrics repair, checked writes and checksummed checkpoints, on real files and processes.

#include <H5Cpp.h>
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "../support/run_fixtures.h"
#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/checkpoint_writer.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_lock.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using test_support::expect_same_archive;
using test_support::metrics_without_time;
using test_support::small_sphere_config;
using ::testing::Not;

// A new, unique, empty folder for one test (ctest -j safe); the test removes it.
fs::path unique_dir() { return test_support::make_unique_dir("rf"); }

// Every file of a folder and its bytes, but the lock (whose holder line each lock rewrites).
std::map<std::string, std::string> folder_state(const fs::path& dir) {
  std::map<std::string, std::string> state;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() != "lock") state[e.path().filename().string()] = read_text(e.path());
  }
  return state;
}

// The iteration column of metrics.csv.
std::vector<std::uint64_t> metric_iterations(const fs::path& p) {
  std::stringstream in(read_text(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::uint64_t> its;
  while (std::getline(in, line)) its.push_back(std::stoull(line.substr(0, line.find(','))));
  return its;
}

std::vector<std::uint64_t> zero_to(std::uint64_t last) {
  std::vector<std::uint64_t> v;
  for (std::uint64_t i = 0; i <= last; ++i) v.push_back(i);
  return v;
}

// Keeps the header and the first rows of metrics.csv (and a torn piece of the next).
void cut_metrics(const fs::path& path, std::size_t rows, bool torn) {
  std::stringstream in(read_text(path));
  std::string line, out;
  for (std::size_t i = 0; i <= rows && std::getline(in, line); ++i) out += line + "\n";
  if (torn && std::getline(in, line)) out += line.substr(0, line.size() / 2);
  std::ofstream(path, std::ios::trunc | std::ios::binary) << out;
}

// Turns a version 3 checkpoint into the version 2 file it wraps: drops the 512-byte user
// block with the file digest (HDF5 addresses are relative to the superblock, so the rest is a
// valid HDF5 file on its own) and sets /version to 2.
void unseal(const fs::path& path) {
  const std::string bytes = read_text(path);
  ASSERT_EQ(bytes.rfind("mixme-checkpoint-digest v1\n", 0), 0u) << path;
  std::ofstream(path, std::ios::trunc | std::ios::binary) << bytes.substr(512);
  H5::H5File file(path.string(), H5F_ACC_RDWR);
  H5::Attribute version = file.openGroup("/").openAttribute("version");
  const int two = 2;
  version.write(H5::PredType::NATIVE_INT, &two);
}

// Turns a run folder into one made before run ids: no run_id file, a version 1 checkpoint
// (no /run_id, /metrics_csv, /attributes_digest, no file digest).
void make_legacy(const fs::path& dir) {
  fs::remove(dir / "run_id");
  unseal(dir / "checkpoint.h5");
  H5::H5File file((dir / "checkpoint.h5").string(), H5F_ACC_RDWR);
  H5::Group root = file.openGroup("/");
  root.removeAttr("run_id");
  root.removeAttr("attributes_digest");
  file.unlink("metrics_csv");
  H5::Attribute version = root.openAttribute("version");
  const int one = 1;
  version.write(H5::PredType::NATIVE_INT, &one);
}

std::string mixme_binary() { return std::string(MIXME_BINARY_DIR) + "/bin/mixme"; }

// Starts `mixme args...` with stdout+stderr into log; returns its pid. rlimit_fsize > 0 caps
// the size of any file it writes (RLIMIT_FSIZE).
pid_t spawn_mixme(const std::vector<std::string>& args, const fs::path& log,
                  rlim_t rlimit_fsize = 0) {
  if (!fs::exists(mixme_binary())) {
    throw std::runtime_error(mixme_binary() + " is missing: build the mixme_cli target first");
  }
  std::vector<std::string> argv_s = {mixme_binary()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (rlimit_fsize > 0) {
      rlimit limit{rlimit_fsize, rlimit_fsize};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for pid (at most timeout); the exit code, 128 + signal, or -1 on timeout.
int wait_exit(pid_t pid, std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

int run_mixme(const std::vector<std::string>& args, const fs::path& log) {
  return wait_exit(spawn_mixme(args, log));
}

// Waits until cond() holds (at most 60 s).
template <typename Cond>
bool eventually(Cond cond) {
  for (int i = 0; i < 3000; ++i) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// A sphere run through the CLI that would take hours, checkpointing every 5 iterations.
std::vector<std::string> endless_sphere(const fs::path& out) {
  return {"train",
          "--task",
          "sphere",
          "--set",
          "iterations=100000000",
          "--set",
          "checkpoint_every=5",
          "--seed",
          "3",
          "--out",
          out.string(),
          "--quiet"};
}

// ---- identity ----

TEST(RunIdentityTest, AnotherRunsCheckpointIsRefusedAndNothingChanges) {
  const fs::path base = unique_dir();
  const fs::path mine = base / "mine", other = base / "other";
  train_new_run(small_sphere_config(6, 1), mine.string(), {.quiet = true});
  ExperimentConfig other_cfg = small_sphere_config(3, 2);
  other_cfg.dimension = 12;
  validate_config(&other_cfg);
  train_new_run(other_cfg, other.string(), {.quiet = true});
  const std::string my_id = read_text(mine / "run_id");
  EXPECT_EQ(read_checkpoint((mine / "checkpoint.h5").string()).run_id + "\n", my_id);
  EXPECT_NE(my_id, read_text(other / "run_id"));

  // Another run's checkpoint at an earlier iteration, copied in.
  fs::copy_file(other / "checkpoint.h5", mine / "checkpoint.h5",
                fs::copy_options::overwrite_existing);
  const auto before = folder_state(mine);
  EXPECT_THAT(error_of([&] { resume_run(mine.string(), {"iterations=10"}, {.quiet = true}); }),
              AllOf(HasSubstr("belongs to run"), HasSubstr("nothing was changed")));
  EXPECT_EQ(folder_state(mine), before);
  // eval and generalise read through load_run: refused too.
  EXPECT_THROW(load_run(mine.string()), InputError);
  EXPECT_NO_THROW(load_run(other.string()));
  fs::remove_all(base);
}

TEST(RunIdentityTest, ConfigCopiedOutOfARunStartsANewRunWithItsOwnId) {
  const fs::path base = unique_dir();
  train_new_run(small_sphere_config(2), (base / "a").string(), {.quiet = true});
  fs::copy_file(base / "a" / "config.yaml", base / "copied.yaml");
  ExperimentConfig cfg;
  apply_config_file((base / "copied.yaml").string(), &cfg);
  validate_config(&cfg);
  const TrainResult r = train_new_run(cfg, (base / "b").string(), {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  const std::string a = read_text(base / "a" / "run_id"), b = read_text(base / "b" / "run_id");
  EXPECT_FALSE(b.empty());
  EXPECT_NE(a, b);
  EXPECT_EQ(read_checkpoint((base / "b" / "checkpoint.h5").string()).run_id + "\n", b);
  EXPECT_EQ(metrics_without_time(base / "a" / "metrics.csv"),
            metrics_without_time(base / "b" / "metrics.csv"));
  fs::remove_all(base);
}

TEST(RunIdentityTest, LegacyFolderResumesExactlyAndIsAdopted) {
  const fs::path base = unique_dir();
  const fs::path whole = base / "whole", legacy = base / "legacy";
  train_new_run(small_sphere_config(9), whole.string(), {.quiet = true});
  train_new_run(small_sphere_config(5), legacy.string(), {.quiet = true});
  make_legacy(legacy);
  ASSERT_EQ(read_checkpoint((legacy / "checkpoint.h5").string()).version, 1);
  EXPECT_NO_THROW(load_run(legacy.string()));  // eval reads legacy folders

  const TrainResult r = resume_run(legacy.string(), {"iterations=9"}, {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  const Checkpoint ckpt = read_checkpoint((legacy / "checkpoint.h5").string());
  EXPECT_EQ(ckpt.version, kCheckpointVersion);
  EXPECT_FALSE(ckpt.run_id.empty());
  EXPECT_EQ(read_text(legacy / "run_id"), ckpt.run_id + "\n");
  EXPECT_THAT(read_text(legacy / "log.txt"), HasSubstr("legacy run folder"));
  EXPECT_EQ(metrics_without_time(whole / "metrics.csv"),
            metrics_without_time(legacy / "metrics.csv"));
  fs::remove_all(base);
}

// Runs base/a (seed 1) and base/b (seed b_seed) of 4 iterations, b made legacy (and a too
// if a_legacy), then b's checkpoint copied over a's: a folder holding a foreign checkpoint.
void put_b_checkpoint_into_a(const fs::path& base, std::uint64_t b_seed, bool a_legacy) {
  train_new_run(small_sphere_config(4, 1), (base / "a").string(), {.quiet = true});
  train_new_run(small_sphere_config(4, b_seed), (base / "b").string(), {.quiet = true});
  if (a_legacy) make_legacy(base / "a");
  make_legacy(base / "b");
  fs::copy_file(base / "b" / "checkpoint.h5", base / "a" / "checkpoint.h5",
                fs::copy_options::overwrite_existing);
}

TEST(RunIdentityTest, LegacyFolderRefusesACheckpointOfAnotherConfig) {
  const fs::path base = unique_dir();
  put_b_checkpoint_into_a(base, 2, true);
  const auto before = folder_state(base / "a");
  EXPECT_THAT(
      error_of([&] { resume_run((base / "a").string(), {"iterations=8"}, {.quiet = true}); }),
      AllOf(HasSubstr("another config"), HasSubstr("seed")));
  EXPECT_EQ(folder_state(base / "a"), before);
  EXPECT_THROW(load_run((base / "a").string()), InputError);
  fs::remove_all(base);
}

TEST(RunIdentityTest, IdFolderRefusesAnOldCheckpointWithoutId) {
  const fs::path base = unique_dir();
  put_b_checkpoint_into_a(base, 1, false);
  EXPECT_THAT(
      error_of([&] { resume_run((base / "a").string(), {"iterations=8"}, {.quiet = true}); }),
      HasSubstr("has no run id"));
  fs::remove_all(base);
}

// ---- lock ----

TEST(RunLockTest, SecondWriterIsRefusedNamingTheHolderAndKillNineLosesOnlyUnsavedWork) {
  const fs::path base = unique_dir();
  const fs::path dir = base / "run";
  const pid_t first = spawn_mixme(endless_sphere(dir), base / "first.log");
  ASSERT_TRUE(eventually([&] { return fs::exists(dir / "checkpoint.h5"); }))
      << read_text(base / "first.log");
  const std::string holder = run_lock_holder(dir.string());
  EXPECT_THAT(holder, HasSubstr("pid=" + std::to_string(first) + " "));
  EXPECT_THAT(holder, HasSubstr("host="));

  // In process: refused, naming the holder.
  EXPECT_THAT(error_of([&] { resume_run(dir.string(), {}, {.quiet = true}); }),
              HasSubstr("in use by pid=" + std::to_string(first)));
  // Another process, at once: exit 2 with the same message; a new run into it too.
  EXPECT_EQ(run_mixme({"train", "--resume", dir.string(), "--quiet"}, base / "second.log"), 2);
  EXPECT_THAT(read_text(base / "second.log"),
              HasSubstr("mixme: error: run folder '" + dir.string() +
                        "' is in use by pid=" + std::to_string(first)));
  EXPECT_EQ(run_mixme(endless_sphere(dir), base / "third.log"), 2);
  // Readers take no lock.
  EXPECT_NO_THROW(load_run(dir.string()));

  // kill -9 at an arbitrary moment: the kernel drops the lock; the checkpoint is whole.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(first, SIGKILL);
  EXPECT_EQ(wait_exit(first), 128 + SIGKILL);
  EXPECT_EQ(run_lock_holder(dir.string()), "");
  const Checkpoint ckpt = read_checkpoint((dir / "checkpoint.h5").string());
  EXPECT_GT(ckpt.iteration, 0u);
  const std::uint64_t target = ckpt.iteration + 3;
  const TrainResult r =
      resume_run(dir.string(), {"iterations=" + std::to_string(target)}, {.quiet = true});
  EXPECT_EQ(r.status, RunStatus::kFinished);
  EXPECT_EQ(metric_iterations(dir / "metrics.csv"), zero_to(target));
  fs::remove_all(base);
}

TEST(RunLockTest, LockIsExclusiveWithinAndAcrossOpens) {
  const fs::path dir = unique_dir();
  {
    RunLock held = RunLock::acquire(dir.string());
    EXPECT_THAT(run_lock_holder(dir.string()), HasSubstr("pid=" + std::to_string(::getpid())));
    EXPECT_THROW(RunLock::acquire(dir.string()), InputError);  // a second open file
  }
  EXPECT_EQ(run_lock_holder(dir.string()), "");
  EXPECT_NO_THROW(RunLock::acquire(dir.string()));
  fs::remove_all(dir);
}

// ---- metrics.csv against the checkpoint ----

TEST(MetricsRepairTest, CutMetricsAreRebuiltFromTheCheckpointWithoutAGap) {
  const fs::path base = unique_dir();
  train_new_run(small_sphere_config(9), (base / "whole").string(), {.quiet = true});
  for (bool torn : {false, true}) {
    const fs::path dir = base / (torn ? "torn" : "cut");
    train_new_run(small_sphere_config(6), dir.string(), {.quiet = true});
    cut_metrics(dir / "metrics.csv", 3, torn);
    resume_run(dir.string(), {"iterations=9"}, {.quiet = true});
    EXPECT_EQ(metric_iterations(dir / "metrics.csv"), zero_to(9));
    EXPECT_EQ(metrics_without_time(base / "whole" / "metrics.csv"),
              metrics_without_time(dir / "metrics.csv"));
    EXPECT_THAT(read_text(dir / "log.txt"), HasSubstr("rebuilt rows 3..6 from the checkpoint"));
  }
  const fs::path gone = base / "gone";
  train_new_run(small_sphere_config(6), gone.string(), {.quiet = true});
  fs::remove(gone / "metrics.csv");
  resume_run(gone.string(), {"iterations=9"}, {.quiet = true});
  EXPECT_EQ(metrics_without_time(base / "whole" / "metrics.csv"),
            metrics_without_time(gone / "metrics.csv"));
  fs::remove_all(base);
}

TEST(MetricsRepairTest, MetricsThatDisagreeWithTheCheckpointAreRefused) {
  const fs::path dir = unique_dir() / "run";
  train_new_run(small_sphere_config(6), dir.string(), {.quiet = true});
  std::string text = read_text(dir / "metrics.csv");
  const std::size_t row2 = text.find("\n2,") + 1;
  text.replace(text.find(',', row2 + 2) + 1, 1, "9");  // edit row 2's evaluations
  std::ofstream(dir / "metrics.csv", std::ios::trunc | std::ios::binary) << text;
  const auto before = folder_state(dir);
  EXPECT_THAT(
      error_of([&] { resume_run(dir.string(), {"iterations=9"}, {.quiet = true}); }),
      AllOf(HasSubstr("(iteration 2) differs from the checkpoint"), HasSubstr("Move it away")));
  EXPECT_EQ(folder_state(dir), before);
  fs::remove_all(dir.parent_path());
}

TEST(MetricsRepairTest, LegacyCheckpointRefusesAGapItCannotFill) {
  const fs::path dir = unique_dir() / "run";
  train_new_run(small_sphere_config(6), dir.string(), {.quiet = true});
  make_legacy(dir);
  cut_metrics(dir / "metrics.csv", 3, false);
  const auto before = folder_state(dir);
  EXPECT_THAT(error_of([&] { resume_run(dir.string(), {"iterations=9"}, {.quiet = true}); }),
              AllOf(HasSubstr("cannot rebuild them"), HasSubstr("iteration 6")));
  EXPECT_EQ(folder_state(dir), before);
  fs::remove_all(dir.parent_path());
}

// ---- failed writes ----

TEST(WriteFailureTest, AtomicWriteToAFullDeviceLeavesTheOldFileAndNoTmp) {
  const fs::path dir = unique_dir();
  const fs::path path = dir / "status";
  write_file_atomically(path.string(), "running\n");
  fs::create_symlink("/dev/full", dir / "status.tmp");  // every write: ENOSPC
  try {
    write_file_atomically(path.string(), "finished\n");
    FAIL();
  } catch (const InputError&) {
    FAIL() << "a failed write is not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("No space left on device"));
  }
  EXPECT_EQ(read_text(path), "running\n");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "status.tmp")));
  fs::remove_all(dir);
}

TEST(WriteFailureTest, MetricsAndLogWritesAreChecked) {
  const fs::path dir = unique_dir();
  fs::create_symlink("/dev/full", dir / "metrics.csv");
  MetricsCsv csv = MetricsCsv::append_to((dir / "metrics.csv").string(), "");
  IterationMetrics m;
  try {
    csv.append(m, 0.0);
    FAIL() << "a failed metrics write went unnoticed";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("metrics.csv"));
    EXPECT_THAT(e.what(), HasSubstr("No space left on device"));
  }
  EXPECT_EQ(csv.rows(), "");  // the failed row is not recorded

  fs::create_directories(dir / "run");
  RunFolder folder = RunFolder::create((dir / "run").string());
  fs::create_symlink("/dev/full", dir / "run" / "log.txt");
  EXPECT_THROW(folder.log("hello"), std::runtime_error);
  EXPECT_NO_THROW(folder.log_best_effort("hello"));
  fs::remove_all(dir);
}

TEST(WriteFailureTest, BackgroundCheckpointFailureReachesTheLoop) {
  const fs::path dir = unique_dir();
  Checkpoint ckpt;  // an empty archive of two cells, one agent of three genes
  ckpt.archive_type = "grid";
  ckpt.num_cells = 2;
  ckpt.descriptor_dim = 1;
  ckpt.centroids = {0.25, 0.75};
  ckpt.filled = {0, 0};
  ckpt.fitness = {NAN, NAN};
  ckpt.descriptors = {NAN, NAN};
  ckpt.agent_sizes = {3};
  ckpt.agents = {std::vector<Gene>(6, 0.0f)};
  {
    CheckpointWriter writer((dir / "missing" / "checkpoint.h5").string());
    writer.submit(ckpt);
    EXPECT_THROW(writer.drain(), std::runtime_error);
    EXPECT_NO_THROW(writer.drain());  // reported once
    EXPECT_THROW(writer.write_now(ckpt), std::runtime_error);
    EXPECT_EQ(writer.written(), 0u);
  }
  CheckpointWriter writer((dir / "checkpoint.h5").string());
  for (int i = 0; i < 5; ++i) {
    ckpt.iteration = i;
    writer.submit(ckpt);
  }
  writer.drain();
  EXPECT_GE(writer.written(), 1u);
  EXPECT_EQ(read_checkpoint((dir / "checkpoint.h5").string()).iteration, 4u);  // newest wins
  EXPECT_FALSE(fs::exists(dir / "checkpoint.h5.tmp"));
  fs::remove_all(dir);
}

// Checks a CLI run that ended on a failed write.
void expect_clean_failure(int code, const fs::path& log, const fs::path& dir) {
  EXPECT_EQ(code, 1) << read_text(log);
  EXPECT_THAT(read_text(log), HasSubstr("mixme: error: "));
  EXPECT_EQ(read_text(dir / "status"), "failed\n");
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
}

TEST(WriteFailureTest, FullDiskEndsTheRunAsFailedWithTheLastCheckpointIntact) {
  const fs::path base = unique_dir();
  const fs::path mnt = base / "mnt";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=24m") != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(base);
    GTEST_SKIP() << "cannot mount a tmpfs here (" << why << "); needs root";
  }
  struct Unmount {  // also when an assertion ends the test early
    fs::path mnt, base;
    ~Unmount() {
      ::umount2(mnt.c_str(), MNT_DETACH);
      std::error_code ec;
      fs::remove_all(base, ec);
    }
  } unmount{mnt, base};
  const fs::path dir = mnt / "run";
  const pid_t pid = spawn_mixme(endless_sphere(dir), base / "run.log");
  ASSERT_TRUE(eventually([&] {
    try {  // a periodic checkpoint past the initial batch
      return read_checkpoint((dir / "checkpoint.h5").string()).iteration >= 5;
    } catch (const InputError&) {
      return false;
    }
  }));
  {
    std::ofstream filler(mnt / "filler", std::ios::binary);
    const std::string block(1 << 16, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  const int code = wait_exit(pid);
  expect_clean_failure(code, base / "run.log", dir);
  EXPECT_THAT(read_text(base / "run.log"), HasSubstr("No space left on device"));
  const Checkpoint ckpt = read_checkpoint((dir / "checkpoint.h5").string());  // intact
  EXPECT_GT(ckpt.iteration, 0u);

  // Space back: the run resumes from its last checkpoint, metrics without a gap.
  fs::remove(mnt / "filler");
  const std::uint64_t target = ckpt.iteration + 2;
  EXPECT_EQ(
      resume_run(dir.string(), {"iterations=" + std::to_string(target)}, {.quiet = true}).status,
      RunStatus::kFinished);
  EXPECT_EQ(metric_iterations(dir / "metrics.csv"), zero_to(target));
}

TEST(WriteFailureTest, FileSizeLimitEndsTheRunAsFailed) {
  const fs::path base = unique_dir();
  const fs::path dir = base / "run";
  // The sphere checkpoint (20x20 grid... here the default 100x100) is ~2 MB: over the limit.
  const int code = wait_exit(spawn_mixme({"train", "--task", "sphere", "--set", "iterations=50",
                                          "--seed", "1", "--out", dir.string(), "--quiet"},
                                         base / "run.log", 1 << 20));
  expect_clean_failure(code, base / "run.log", dir);
  EXPECT_THAT(read_text(base / "run.log"), HasSubstr("File too large"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.h5"));
  fs::remove_all(base);
}

// ---- checksums ----

// Flips one byte at offset of path.
void flip_byte(const fs::path& path, std::uint64_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(offset));
  f.put(static_cast<char>(c ^ 0x5a));
}

// The file offset and size of the first chunk of every dataset of a checkpoint.
std::map<std::string, std::pair<haddr_t, hsize_t>> dataset_chunks(const fs::path& path) {
  std::map<std::string, std::pair<haddr_t, hsize_t>> chunks;
  H5::H5File file(path.string(), H5F_ACC_RDONLY);
  std::vector<std::string> names = {"/centroids",   "/filled",     "/fitness",
                                    "/descriptors", "/fill_order", "/metrics_csv"};
  for (hsize_t i = 0; i < file.openGroup("/agents").getNumObjs(); ++i) {
    names.push_back("/agents/" + std::to_string(i));
  }
  for (const auto& name : names) {
    H5::DataSet ds = file.openDataSet(name);
    hsize_t offset[2] = {0, 0};
    unsigned mask = 0;
    haddr_t addr = 0;
    hsize_t size = 0;
    const H5::DataSpace space = ds.getSpace();
    if (H5Dget_chunk_info(ds.getId(), space.getId(), 0, offset, &mask, &addr, &size) >= 0) {
      chunks[name] = {addr, size};
    }
  }
  return chunks;
}

// Version 3: any changed byte after the digest header is caught before HDF5 parses the file
// (HDF5 can loop or crash on some damage: fuzz/known); a damaged header too. Bytes of the
// header's zero padding are not covered: a flip there must leave the checkpoint as it was.
TEST(ChecksumTest, AChangedByteOfAVersion3FileNeverReachesHdf5) {
  const fs::path base = unique_dir();
  train_new_run(small_sphere_config(5), (base / "run").string(), {.quiet = true});
  const fs::path good = base / "run" / "checkpoint.h5";
  const Checkpoint expected = read_checkpoint(good.string());
  ASSERT_EQ(expected.version, 3);
  const std::uint64_t size = fs::file_size(good);
  std::vector<std::uint64_t> offsets = {0, 5, 26, 27, 30, 40, 511, 512, 513, 520, size - 1};
  for (std::uint64_t k = 1; k < 300; ++k) offsets.push_back(512 + k * (size - 512) / 300);
  for (std::uint64_t offset : offsets) {
    const fs::path bad = base / "bad.h5";
    fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
    flip_byte(bad, offset);
    try {
      const Checkpoint read = read_checkpoint(bad.string());
      EXPECT_LT(offset, 512u) << "a flipped byte at " << offset << " went unnoticed";
      EXPECT_EQ(read.config_yaml, expected.config_yaml);
      EXPECT_EQ(read.fitness.size(), expected.fitness.size());
    } catch (const InputError& e) {
      if (offset >= 512) EXPECT_THAT(e.what(), HasSubstr("do not match the digest")) << offset;
    }
  }
  // Truncated or extended after the header: the size in the header says so.
  fs::copy_file(good, base / "long.h5", fs::copy_options::overwrite_existing);
  std::ofstream(base / "long.h5", std::ios::app | std::ios::binary) << "x";
  EXPECT_THROW(read_checkpoint((base / "long.h5").string()), InputError);
  // A version 3 file stripped of its digest header is refused, not read unchecked.
  fs::copy_file(good, base / "stripped.h5", fs::copy_options::overwrite_existing);
  {
    const std::string bytes = read_text(base / "stripped.h5");
    std::ofstream(base / "stripped.h5", std::ios::trunc | std::ios::binary) << bytes.substr(512);
  }
  EXPECT_THAT(error_of([&] { read_checkpoint((base / "stripped.h5").string()); }),
              HasSubstr("without its digest header"));
  fs::remove_all(base);
}

// Version 2 files (no file digest) still checksum every dataset.
TEST(ChecksumTest, FlippedBytesInEveryDatasetOfAVersion2FileAreDetected) {
  const fs::path base = unique_dir();
  train_new_run(small_sphere_config(5), (base / "run").string(), {.quiet = true});
  const fs::path good = base / "run" / "checkpoint.h5";
  unseal(good);
  ASSERT_EQ(read_checkpoint(good.string()).version, 2);
  const auto chunks = dataset_chunks(good);
  ASSERT_EQ(chunks.size(), 6u + read_checkpoint(good.string()).agents.size());
  for (const auto& [name, chunk] : chunks) {
    for (double where : {0.0, 0.5, 0.999}) {
      const fs::path bad = base / "bad.h5";
      fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
      flip_byte(bad, chunk.first + static_cast<std::uint64_t>(where * (chunk.second - 1)));
      try {
        read_checkpoint(bad.string());
        FAIL() << "a flipped byte in " << name << " went unnoticed";
      } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("corrupt: dataset " + name)) << e.what();
      }
    }
  }
  fs::remove_all(base);
}

TEST(ChecksumTest, FlippedBytesInTheAttributesAreDetected) {
  const fs::path base = unique_dir();
  train_new_run(small_sphere_config(5), (base / "run").string(), {.quiet = true});
  const fs::path good = base / "run" / "checkpoint.h5";
  const std::string bytes = read_text(good);
  for (const std::string needle :
       {std::string("batch_size: 64"), read_text(base / "run" / "run_id").substr(0, 15)}) {
    const std::size_t at = bytes.find(needle);
    ASSERT_NE(at, std::string::npos) << needle;
    const fs::path bad = base / "bad.h5";
    fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
    flip_byte(bad, at + needle.size() - 1);
    EXPECT_THROW(
        {
          try {
            read_checkpoint(bad.string());
          } catch (const InputError& e) {
            EXPECT_THAT(e.what(), HasSubstr("corrupt"));
            throw;
          }
        },
        InputError);
  }
  fs::remove_all(base);
}

// ---- checkpoint policy ----

TEST(CheckpointPolicyTest, TimedBackgroundCheckpointsResumeBitForBit) {
  const fs::path base = unique_dir();
  ExperimentConfig whole_cfg = small_sphere_config(12);
  whole_cfg.checkpoint_every = 0;
  whole_cfg.checkpoint_seconds = 0;  // only after the initial batch and at the end
  train_new_run(whole_cfg, (base / "whole").string(), {.quiet = true});
  EXPECT_THAT(read_text(base / "whole" / "log.txt"), HasSubstr("(2 checkpoints written)"));

  ExperimentConfig timed = small_sphere_config(7);
  timed.checkpoint_every = 0;
  timed.checkpoint_seconds = 1e-9;  // due after every iteration
  train_new_run(timed, (base / "timed").string(), {.quiet = true});
  // At least the initial and the final one (more when the writer was free; timing-dependent).
  EXPECT_THAT(read_text(base / "timed" / "log.txt"),
              ::testing::ContainsRegex("\\(([2-9]|[1-9][0-9]+) checkpoints written\\)"));
  resume_run((base / "timed").string(), {"iterations=12", "checkpoint_seconds=0.5"},
             {.quiet = true});
  EXPECT_EQ(metrics_without_time(base / "whole" / "metrics.csv"),
            metrics_without_time(base / "timed" / "metrics.csv"));
  expect_same_archive(read_checkpoint((base / "whole" / "checkpoint.h5").string()),
                      read_checkpoint((base / "timed" / "checkpoint.h5").string()));
  fs::remove_all(base);
}

}  // namespace
}  // namespace mixme
