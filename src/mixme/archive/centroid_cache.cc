#include "mixme/archive/centroid_cache.h"

#include <unistd.h>

#include <atomic>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "mixme/core/rng.h"

namespace mixme {
namespace {

constexpr char kMagic[8] = {'M', 'I', 'X', 'M', 'E', 'C', 'V', 'T'};
// Bump when compute_cvt_centroids changes its output for the same key.
constexpr std::uint64_t kFormatVersion = 1;

// The header: every key field as 64-bit words (doubles by bit pattern).
std::vector<std::uint64_t> key_words(const CvtKey& key) {
  std::vector<std::uint64_t> words = {kFormatVersion,  key.num_cells, key.dim,
                                      key.num_samples, key.seed,      key.options.max_iterations};
  for (double v : key.low) words.push_back(std::bit_cast<std::uint64_t>(v));
  for (double v : key.high) words.push_back(std::bit_cast<std::uint64_t>(v));
  return words;
}

std::uint64_t checksum(const std::uint64_t* words, std::size_t n, std::uint64_t h) {
  for (std::size_t i = 0; i < n; ++i) h = mix64(h ^ words[i]);
  return h;
}

std::uint64_t data_checksum(const std::vector<std::uint64_t>& header,
                            const std::vector<double>& centroids) {
  std::uint64_t h = checksum(header.data(), header.size(), 0x6d69786d65637674ULL);
  for (double v : centroids) h = mix64(h ^ std::bit_cast<std::uint64_t>(v));
  return h;
}

std::optional<std::filesystem::path> env_path(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || value[0] == '\0') return std::nullopt;
  return std::filesystem::path(value);
}

}  // namespace

std::optional<std::filesystem::path> default_centroid_cache_dir() {
  if (auto dir = env_path("MIXME_CACHE_DIR")) return dir;
  if (auto dir = env_path("XDG_CACHE_HOME")) return *dir / "mixme";
  if (auto dir = env_path("HOME")) return *dir / ".cache" / "mixme";
  return std::nullopt;
}

std::filesystem::path centroid_cache_file(const std::filesystem::path& dir, const CvtKey& key) {
  const auto words = key_words(key);
  char name[96];
  std::snprintf(name, sizeof(name), "cvt_%zu_d%zu_%016llx.bin", key.num_cells, key.dim,
                static_cast<unsigned long long>(checksum(words.data(), words.size(), 0)));
  return dir / name;
}

std::optional<std::vector<double>> read_cached_centroids(const std::filesystem::path& dir,
                                                         const CvtKey& key) {
  std::ifstream in(centroid_cache_file(dir, key), std::ios::binary);
  if (!in) return std::nullopt;
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    return std::nullopt;
  }
  const auto expected = key_words(key);
  std::vector<std::uint64_t> header(expected.size());
  if (!in.read(reinterpret_cast<char*>(header.data()), header.size() * sizeof(std::uint64_t)) ||
      header != expected) {
    return std::nullopt;
  }
  std::vector<double> centroids(key.num_cells * key.dim);
  std::uint64_t stored_checksum = 0;
  if (!in.read(reinterpret_cast<char*>(centroids.data()), centroids.size() * sizeof(double)) ||
      !in.read(reinterpret_cast<char*>(&stored_checksum), sizeof(stored_checksum))) {
    return std::nullopt;
  }
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;  // trailing bytes
  if (stored_checksum != data_checksum(header, centroids)) return std::nullopt;
  return centroids;
}

bool write_cached_centroids(const std::filesystem::path& dir, const CvtKey& key,
                            const std::vector<double>& centroids) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) return false;
  const std::filesystem::path target = centroid_cache_file(dir, key);
  // Unique per process and call, so concurrent writers never share a temporary file.
  static std::atomic<std::uint64_t> counter{0};
  std::filesystem::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const auto header = key_words(key);
  const std::uint64_t sum = data_checksum(header, centroids);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof(kMagic));
    out.write(reinterpret_cast<const char*>(header.data()), header.size() * sizeof(std::uint64_t));
    out.write(reinterpret_cast<const char*>(centroids.data()), centroids.size() * sizeof(double));
    out.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, error);
      return false;
    }
  }
  std::filesystem::rename(tmp, target, error);
  if (error) {
    std::filesystem::remove(tmp, error);
    return false;
  }
  return true;
}

std::vector<double> cvt_centroids(const CvtKey& key,
                                  const std::optional<std::filesystem::path>& dir,
                                  bool* cache_hit) {
  if (dir) {
    if (auto cached = read_cached_centroids(*dir, key)) {
      if (cache_hit) *cache_hit = true;
      return *std::move(cached);
    }
  }
  if (cache_hit) *cache_hit = false;
  std::vector<double> centroids = compute_cvt_centroids(key.num_cells, key.dim, key.low, key.high,
                                                        key.num_samples, key.seed, key.options);
  if (dir) write_cached_centroids(*dir, key, centroids);
  return centroids;
}

}  // namespace mixme
