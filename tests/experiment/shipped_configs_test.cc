// Every config shipped in configs/ loads and validates, and the paper configs carry the
// paper's settings (appendix table of sigma_iso, sigma_line, eta per robot and hidden size).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <tuple>

#include "mixme/experiment/config.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

ExperimentConfig load(const fs::path& p) {
  ExperimentConfig cfg;
  apply_config_file(p.string(), &cfg);
  validate_config(&cfg);
  return cfg;
}

using Hyper = std::tuple<double, double, double>;  // iso, line, eta
const std::map<std::pair<std::string, int>, Hyper>& paper_table() {
  static const std::map<std::pair<std::string, int>, Hyper> t = {
      {{"ant", 16}, {0.001, 1.0, 32}},           {{"ant", 32}, {0.001, 1.0, 64}},
      {{"ant", 64}, {0.001, 1.0, 128}},          {{"ant", 128}, {0.001, 1.0, 128}},
      {{"ant", 256}, {0.001, 1.0, 128}},         {{"halfcheetah", 16}, {0.01, 0.1, 128}},
      {{"halfcheetah", 32}, {0.001, 0.1, 128}},  {{"halfcheetah", 64}, {0.001, 0.1, 128}},
      {{"halfcheetah", 128}, {0.001, 0.1, 128}}, {{"halfcheetah", 256}, {0.001, 0.1, 128}},
      {{"hopper", 16}, {0.001, 0.1, 8}},         {{"hopper", 32}, {0.001, 0.1, 16}},
      {{"hopper", 64}, {0.001, 0.1, 16}},        {{"hopper", 128}, {0.001, 0.1, 64}},
      {{"hopper", 256}, {0.001, 0.1, 128}},      {{"humanoid", 16}, {0.001, 1.0, 32}},
      {{"humanoid", 32}, {0.001, 1.0, 64}},      {{"humanoid", 64}, {0.001, 1.0, 128}},
      {{"humanoid", 128}, {0.001, 1.0, 128}},    {{"humanoid", 256}, {0.001, 1.0, 128}},
      {{"walker2d", 16}, {0.001, 0.1, 4}},       {{"walker2d", 32}, {0.001, 0.1, 4}},
      {{"walker2d", 64}, {0.01, 0.1, 8}},        {{"walker2d", 128}, {0.001, 0.1, 8}},
      {{"walker2d", 256}, {0.01, 0.01, 8}},
  };
  return t;
}

void expect_paper_hyper(const ExperimentConfig& cfg, const fs::path& p) {
  ASSERT_EQ(cfg.policy_hidden.size(), 2u) << p;
  const int h = static_cast<int>(cfg.policy_hidden[0]);
  const auto it = paper_table().find({cfg.env, h});
  ASSERT_NE(it, paper_table().end()) << p;
  EXPECT_EQ(cfg.variation.iso_sigma, std::get<0>(it->second)) << p;
  EXPECT_EQ(cfg.variation.line_sigma, std::get<1>(it->second)) << p;
  EXPECT_EQ(cfg.variation.eta, std::get<2>(it->second)) << p;
  EXPECT_EQ(cfg.archive_type, "cvt") << p;
  EXPECT_EQ(cfg.archive_cells, 1024u) << p;
}

TEST(ShippedConfigsTest, PaperConfigsHoldThePaperSettings) {
  const fs::path dir = fs::path(MIXME_SOURCE_DIR) / "configs" / "paper";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const ExperimentConfig cfg = load(entry.path());
    EXPECT_EQ(cfg.iterations, 1000u) << entry.path();
    EXPECT_EQ(cfg.batch_size, 4096u) << entry.path();
    EXPECT_EQ(cfg.episode_length, 300u) << entry.path();
    EXPECT_EQ(cfg.policy_hidden, (std::vector<std::uint64_t>{64, 64})) << entry.path();
    expect_paper_hyper(cfg, entry.path());
    EXPECT_EQ(entry.path().stem().string(), cfg.env + "-" + cfg.method);
    ++count;
  }
  EXPECT_EQ(count, 15);
}

TEST(ShippedConfigsTest, PolicySizeConfigsCoverEveryHiddenSize) {
  const fs::path dir = fs::path(MIXME_SOURCE_DIR) / "configs" / "paper" / "policy-size";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const ExperimentConfig cfg = load(entry.path());
    EXPECT_EQ(cfg.batch_size, 1024u) << entry.path();
    expect_paper_hyper(cfg, entry.path());
    ++count;
  }
  EXPECT_EQ(count, 5 * 3 * 5);
}

TEST(ShippedConfigsTest, QuickConfigsAreSmall) {
  const fs::path dir = fs::path(MIXME_SOURCE_DIR) / "configs" / "quick";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const ExperimentConfig cfg = load(entry.path());
    EXPECT_LE(cfg.batch_size * cfg.iterations * cfg.episode_length, 256u * 60u * 200u)
        << entry.path();
    ++count;
  }
  EXPECT_EQ(count, 17);  // 5 robots x 3 methods + simple_spread-mixme, simple_spread-pga-mixme
}

}  // namespace
}  // namespace mixme
