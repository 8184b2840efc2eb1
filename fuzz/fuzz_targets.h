#pragma once
// The fuzz targets of the readers that take files from users, shared by the libFuzzer
// programs (fuzz/*_fuzzer.cc, built with -DMIXME_FUZZ=ON) and the regression test that replays
// fuzz/corpus and fuzz/regressions on every build (tests/experiment/fuzz_regression_test.cc).
//
// Contract checked: on any input a reader either succeeds or throws InputError (the CLI's
// "mixme: error: ..." exit 2). Any other exception escapes the target and so counts as a
// crash, as do sanitizer reports, aborts and allocations beyond libFuzzer's -rss_limit_mb.

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/metrics_csv.h"

namespace mixme::fuzz {

// A folder of this process (mkdtemp under $TMPDIR) for the file-based readers.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "mixme_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline std::string write_input(const std::string& name, const std::uint8_t* data,
                               std::size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// config.yaml / --config: parse, validate, and the resolved YAML must read back the same.
inline void config_target(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ExperimentConfig cfg;
  try {
    apply_config_yaml(text, "fuzz", &cfg);
    validate_config(&cfg);
  } catch (const InputError&) {
    return;
  }
  const std::string yaml = config_to_yaml(cfg);
  const ExperimentConfig again = config_from_yaml(yaml, "fuzz round trip");
  if (config_to_yaml(again) != yaml) throw std::logic_error("config YAML does not round-trip");
}

// checkpoint.h5 (train --resume, eval, generalise, render).
inline void checkpoint_target(const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input("checkpoint.h5", data, size);
  try {
    const Checkpoint ckpt = read_checkpoint(path);
    (void)ckpt;
  } catch (const InputError&) {
  }
}

// metrics.csv as `train --resume` reads it: the first byte picks the resumed iteration.
inline void metrics_target(const std::uint8_t* data, std::size_t size) {
  const std::uint64_t last_iteration = size > 0 ? data[0] % 16 : 0;
  const std::string path = write_input("metrics.csv", data + (size > 0), size > 0 ? size - 1 : 0);
  try {
    MetricsCsv csv = MetricsCsv::resume(path, last_iteration);
    (void)csv;
  } catch (const InputError&) {
  }
}

}  // namespace mixme::fuzz
