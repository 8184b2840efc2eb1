// The archive explorer's replays (mixme/view/replay.h) and page (mixme/view/page.h): a replay
// is the episode `mixme eval --cell C` plays, bit for bit; frames survive the page's encoding
// within its quantisation; the page carries the run's data and nothing that ends a script.

#include "mixme/view/replay.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/train.h"
#include "mixme/view/page.h"

namespace mixme {
namespace {

using test_support::UniqueTempDir;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// A replay of one episode scores what the engine's evaluation of that episode scored: its
// return and descriptor bit for bit, and as many control steps.
void expect_replay_equals_evaluation(const Replay& r, const EliteEvaluation& e) {
  EXPECT_TRUE(same_bits(r.total_reward, e.episode_fitness[0]))
      << r.total_reward << " vs " << e.episode_fitness[0];
  ASSERT_EQ(r.descriptor.size(), e.mean_descriptor.size());
  for (std::size_t k = 0; k < r.descriptor.size(); ++k) {
    EXPECT_TRUE(same_bits(r.descriptor[k], e.mean_descriptor[k]))
        << r.descriptor[k] << " vs " << e.mean_descriptor[k];
  }
  EXPECT_EQ(static_cast<std::uint64_t>(r.steps), e.env_steps);
}

// Up to `count` spread elites of a run (at least two), their replays of episode `episode` and
// the engine's evaluation of that episode (mixme eval --cell C: the run's seed).
struct ReplaysAndEvaluations {
  std::vector<CellIndex> cells;
  Replays recorded;
  std::vector<EliteEvaluation> evals;
};
ReplaysAndEvaluations replay_and_evaluate(const StoredRun& run, std::size_t count,
                                          std::uint64_t episode) {
  ReplaysAndEvaluations out;
  out.cells = spread_stored_elites(run.checkpoint, count);
  EXPECT_GE(out.cells.size(), 2u);
  out.recorded = record_replays(run, out.cells, episode);
  out.evals = evaluate_elites(run, out.cells, 1, run.checkpoint.seed, {}, episode);
  EXPECT_EQ(out.recorded.replays.size(), out.cells.size());
  EXPECT_EQ(out.evals.size(), out.cells.size());
  return out;
}

// A tiny run: mixme, 3 iterations, a small CVT archive, one hidden layer of 8; 0 leaves the
// task's default.
struct TinyRun {
  const char* env;
  std::uint64_t seed;
  std::uint64_t batch_size;
  std::uint64_t cells;        // of the CVT
  std::uint64_t cvt_samples;  // for its k-means
  std::uint64_t threads;
  std::uint64_t episode_length = 0;
  std::uint64_t agents = 0;
};

// The folder of run r, trained once per test binary (as `name`) in a folder of its own.
const std::string& trained_once(const TinyRun& r, const std::string& name) {
  static UniqueTempDir root("view");
  static std::map<std::string, std::string> dirs;
  if (const auto it = dirs.find(name); it != dirs.end()) return it->second;
  ExperimentConfig cfg;
  cfg.env = r.env;
  cfg.method = "mixme";
  cfg.iterations = 3;
  cfg.archive_type = "cvt";
  cfg.policy_hidden = {8};
  cfg.seed = r.seed;
  cfg.batch_size = r.batch_size;
  cfg.archive_cells = r.cells;
  cfg.archive_cvt_samples = r.cvt_samples;
  cfg.threads = r.threads;
  if (r.episode_length != 0) cfg.episode_length = r.episode_length;
  if (r.agents != 0) cfg.agents = r.agents;
  validate_config(&cfg);
  const std::string dir = root.file(name);
  train_new_run(cfg, dir, {.quiet = true});
  return dirs[name] = dir;
}

// The tiny runs of these tests (TinyRun's fields in order):
// a Hopper run of a few seconds, 32 teams, 80-step episodes, a 64-cell CVT;
constexpr TinyRun kHopperRun{"hopper", 5, 32, 64, 4000, 2, 80, 0};
// a simple_spread run of 4 agents, 16 teams, a 16-cell CVT.
constexpr TinyRun kParticleRun{"simple_spread", 3, 16, 16, 2000, 1, 0, 4};

const std::string& tiny_hopper_run() { return trained_once(kHopperRun, "hopper"); }
const std::string& tiny_particle_run() { return trained_once(kParticleRun, "spread"); }

TEST(ReplayTest, EqualsTheEngineEvaluationOfTheCellBitForBit) {
  const StoredRun run = load_run(tiny_hopper_run());
  for (const std::uint64_t episode : {0ull, 3ull}) {
    const ReplaysAndEvaluations both = replay_and_evaluate(run, 4, episode);
    const std::vector<CellIndex>& cells = both.cells;
    const std::vector<EliteEvaluation>& evals = both.evals;
    ASSERT_GE(cells.size(), 2u);
    ASSERT_EQ(both.recorded.replays.size(), cells.size());
    for (std::size_t t = 0; t < cells.size(); ++t) {
      const Replay& r = both.recorded.replays[t];
      SCOPED_TRACE("cell " + std::to_string(cells[t]) + " episode " + std::to_string(episode));
      EXPECT_EQ(r.cell, cells[t]);
      expect_replay_equals_evaluation(r, evals[t]);
      EXPECT_EQ(r.num_frames(), r.steps + 1);
      EXPECT_TRUE(same_bits(r.archived_fitness, run.checkpoint.fitness[cells[t]]));
    }
  }
}

TEST(ReplayTest, ParticleReplaysEqualTheEngineEvaluationAndDrawEveryParticle) {
  const StoredRun run = load_run(tiny_particle_run());
  const auto [cells, recorded, evals] = replay_and_evaluate(run, 3, 2);
  ASSERT_GE(cells.size(), 2u);
  ASSERT_EQ(recorded.replays.size(), cells.size());
  // World, 4 agents (their colours), 4 landmarks; a floor and one sphere per particle.
  ASSERT_EQ(recorded.model.body_names.size(), 9u);
  EXPECT_EQ(recorded.model.robot, "simple_spread");
  EXPECT_EQ(recorded.model.agent_names.size(), 4u);
  EXPECT_EQ(recorded.model.body_agent, (std::vector<int>{-1, 0, 1, 2, 3, -1, -1, -1, -1}));
  ASSERT_EQ(recorded.model.geoms.size(), 9u);
  EXPECT_EQ(recorded.model.descriptor_names.size(), 4u);
  for (std::size_t t = 0; t < cells.size(); ++t) {
    const Replay& r = recorded.replays[t];
    SCOPED_TRACE("cell " + std::to_string(cells[t]));
    expect_replay_equals_evaluation(r, evals[t]);
    EXPECT_EQ(r.steps, 25);
    ASSERT_EQ(r.num_frames(), 26);
    // Agents move; landmarks stay; everything lies in the plane z = 0.
    const auto at = [&](int f, int b, int k) { return r.frames[(f * 9 + b) * 7 + k]; };
    EXPECT_NE(at(0, 1, 0), at(25, 1, 0));
    EXPECT_EQ(at(0, 5, 0), at(25, 5, 0));
    for (int f = 0; f < 26; ++f) {
      for (int b = 0; b < 9; ++b) EXPECT_EQ(at(f, b, 2), 0.0);
    }
  }
}

TEST(ReplayTest, FramesMoveAndBodiesAreColouredByTheirAgent) {
  const StoredRun run = load_run(tiny_hopper_run());
  const CellIndex best = best_stored_elite(run.checkpoint);
  const Replays recorded = record_replays(run, {best}, 0, 30);
  const Replay& r = recorded.replays[0];
  EXPECT_LE(r.steps, 30);
  const ReplayModel& m = recorded.model;
  EXPECT_EQ(m.robot, "hopper");
  ASSERT_EQ(static_cast<int>(m.body_agent.size()), r.num_bodies);
  // Hopper's three agents (thigh, leg, foot) each drive one body; the world and torso none.
  EXPECT_EQ(m.agent_names.size(), 3u);
  EXPECT_EQ(m.body_agent[0], -1);
  EXPECT_EQ(m.body_agent[1], -1);
  std::vector<int> bodies_of_agent(3, 0);
  for (const int a : m.body_agent) {
    if (a >= 0) ++bodies_of_agent[a];
  }
  EXPECT_EQ(bodies_of_agent, std::vector<int>({1, 1, 1}));
  for (const ReplayGeom& g : m.geoms) {
    const int a = m.body_agent[g.body];
    if (a < 0) continue;
    float rgb[3];
    agent_colour(a, rgb);
    EXPECT_EQ(std::vector<float>(g.rgba, g.rgba + 3), std::vector<float>(rgb, rgb + 3));
  }
  // the torso (body 1) moves between the first and the last frame
  const int last = r.num_frames() - 1;
  const double* p0 = &r.frames[(0 * r.num_bodies + 1) * 7];
  const double* p1 = &r.frames[(static_cast<std::size_t>(last) * r.num_bodies + 1) * 7];
  EXPECT_GT(std::abs(p0[0] - p1[0]) + std::abs(p0[2] - p1[2]), 1e-4);
  // quaternions are unit
  for (int f = 0; f <= last; ++f) {
    const double* q = &r.frames[(static_cast<std::size_t>(f) * r.num_bodies + 2) * 7 + 3];
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-9);
  }
}

TEST(ReplayTest, EncodingRoundTripsWithinTheQuantisation) {
  const StoredRun run = load_run(tiny_hopper_run());
  const Replays recorded = record_replays(run, {best_stored_elite(run.checkpoint)});
  const Replay& r = recorded.replays[0];
  const EncodedFrames e = encode_frames(r);
  const int nb = r.num_bodies - 1;
  EXPECT_EQ(e.raw_bytes, static_cast<std::size_t>(nb) * 7 * r.num_frames() * 2);
  const std::vector<double> back = decode_frames(e, r.num_bodies, r.num_frames());
  ASSERT_EQ(back.size(), static_cast<std::size_t>(nb) * 7 * r.num_frames());
  for (int f = 0; f < r.num_frames(); ++f) {
    for (int b = 1; b <= nb; ++b) {
      for (int k = 0; k < 7; ++k) {
        const double x = r.frames[(static_cast<std::size_t>(f) * r.num_bodies + b) * 7 + k];
        const double y = back[(static_cast<std::size_t>(f) * nb + b - 1) * 7 + k];
        const double step = k < 3 ? (e.hi[k] - e.lo[k]) / 65534.0 : 1.0 / 32767.0;
        ASSERT_LE(std::abs(x - y), 0.5 * step + 1e-12)
            << "frame " << f << " body " << b << " k " << k;
      }
    }
  }
}

TEST(ViewPageTest, HoldsTheRunAndItsReplaysAndOneScriptPerAsset) {
  const StoredRun run = load_run(tiny_hopper_run());
  ViewOptions options;
  const CellIndex best = best_stored_elite(run.checkpoint);
  std::vector<CellIndex> filled = stored_elites(run.checkpoint);
  const CellIndex other = filled[0] == best ? filled[1] : filled[0];
  options.cells = {other, best};
  options.replays = 5;
  const ViewPage page = view_page(run, options);
  ASSERT_GE(page.replay_cells.size(), 2u);
  EXPECT_EQ(page.replay_cells[0], best);  // the best first, then --cells
  EXPECT_EQ(page.replay_cells[1], other);
  EXPECT_EQ(page.replay_cells.size(), std::min<std::size_t>(5, filled.size()));
  EXPECT_NE(page.html.find("\"cell\":" + std::to_string(other)), std::string::npos);
  EXPECT_NE(page.html.find("REVISION=\"111\""), std::string::npos);         // three.js inlined
  EXPECT_NE(page.html.find("Upstream-Name: three.js"), std::string::npos);  // and its licence
  // one <script> per asset: nothing inside a script ends it early
  std::size_t opens = 0, closes = 0;
  for (std::size_t at = 0; (at = page.html.find("<script", at)) != std::string::npos; ++at) ++opens;
  for (std::size_t at = 0; (at = page.html.find("</script", at)) != std::string::npos; ++at)
    ++closes;
  EXPECT_EQ(opens, 4u);
  EXPECT_EQ(closes, 4u);
  EXPECT_EQ(page.html.find("src=\"http"), std::string::npos);  // nothing fetched
  EXPECT_GT(page.replay_bytes, 0u);
}

TEST(ViewPageTest, RefusesCellsWithoutElites) {
  const StoredRun run = load_run(tiny_hopper_run());
  ViewOptions options;
  options.cells = {static_cast<CellIndex>(run.checkpoint.num_cells)};
  EXPECT_THROW(view_page(run, options), InputError);
  for (std::size_t c = 0; c < run.checkpoint.num_cells; ++c) {
    if (!run.checkpoint.filled[c]) {
      options.cells = {static_cast<CellIndex>(c)};
      EXPECT_THROW(view_page(run, options), InputError);
      break;
    }
  }
}

}  // namespace
}  // namespace mixme
