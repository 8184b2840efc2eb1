#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/render/episode_player.h"
#include "mixme/render/episode_video.h"
#include "mixme/render/offscreen_context.h"
#include "mixme/render/scene_renderer.h"
#include "mixme/render/video_encoder.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "mixme_render_test_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> pngs_in(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Frames of a video counted by ffprobe (decoding every frame).
int ffprobe_frames(const fs::path& video) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 "
      "-show_entries stream=nb_read_frames -of csv=p=0 '" +
      video.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  int frames = -1;
  if (std::fscanf(p, "%d", &frames) != 1) frames = -1;
  pclose(p);
  return frames;
}

// A team of `views` with lecun-uniform genes from a fixed stream.
std::vector<Gene> random_team(const TeamPolicy& policy, const std::vector<std::size_t>& hidden,
                              std::uint64_t seed) {
  std::vector<Gene> genes(policy.layout().total());
  for (std::size_t i = 0; i < policy.num_agents(); ++i) {
    Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, i);
    lecun_uniform_init(agent_mlp_shape(policy.views()[i], hidden), rng,
                       genes.data() + policy.layout().agent_offset(i));
  }
  return genes;
}

TEST(VideoEncoderTest, ArgumentsNameBothOutputs) {
  VideoOutput o;
  o.video_path = "out/elite.mp4";
  o.frames_dir = "frames";
  o.width = 64;
  o.height = 48;
  o.fps = 20;
  const std::vector<std::string> args = ffmpeg_arguments(o);
  EXPECT_EQ(args.front(), "ffmpeg");
  EXPECT_NE(std::find(args.begin(), args.end(), "64x48"), args.end());
  EXPECT_NE(std::find(args.begin(), args.end(), "libx264"), args.end());
  EXPECT_NE(std::find(args.begin(), args.end(), "out/elite.mp4"), args.end());
  EXPECT_EQ(args.back(), "frames/frame_%05d.png");
}

TEST(VideoEncoderTest, RejectsMissingOutputsAndBadSizes) {
  VideoOutput o;
  EXPECT_THROW(VideoEncoder{o}, InputError);
  const TempDir scratch;
  o.frames_dir = (scratch.path() / "unused").string();
  o.width = 4;
  EXPECT_THROW(VideoEncoder{o}, InputError);
  o.width = 64;
  o.fps = 0;
  EXPECT_THROW(VideoEncoder{o}, InputError);
}

TEST(VideoEncoderTest, WritesEveryFrameToVideoAndPngs) {
  TempDir tmp;
  VideoOutput o;
  o.video_path = (tmp.path() / "pattern.mp4").string();
  o.frames_dir = (tmp.path() / "frames").string();
  o.width = 33;  // odd: padded for yuv420p
  o.height = 24;
  o.fps = 10;
  VideoEncoder encoder(o);
  std::vector<std::uint8_t> rgb(33 * 24 * 3);
  for (int f = 0; f < 7; ++f) {
    std::fill(rgb.begin(), rgb.end(), static_cast<std::uint8_t>(30 * f));
    encoder.add_frame(rgb.data());
  }
  encoder.finish();
  EXPECT_EQ(encoder.frames(), 7);
  EXPECT_EQ(pngs_in(o.frames_dir).size(), 7u);
  EXPECT_EQ(ffprobe_frames(o.video_path), 7);
}

TEST(EpisodePlayerTest, FramesAreInitialStatePlusSteps) {
  auto robot = make_robot("hopper");
  const Descriptor feet = make_descriptor(*robot, parse_descriptor_kind("feet_contact"));
  const std::vector<std::size_t> hidden = {8, 8};
  TeamPolicy policy(robot->model(), agent_views(*robot, false, ""), hidden);
  EXPECT_EQ(policy.num_agents(), 3u);
  const std::vector<Gene> team = random_team(policy, hidden, 3);
  EpisodeOptions options;
  options.length = 40;
  options.seed = 11;
  options.cell = 5;
  int frames = 0;
  std::vector<double> heights;
  const EpisodeSummary summary =
      play_episode(*robot, feet, policy, team.data(), options, [&](const mjData* d, int step) {
        EXPECT_EQ(step, frames);
        ++frames;
        heights.push_back(d->qpos[1]);
      });
  EXPECT_GE(summary.steps, 1);
  EXPECT_LE(summary.steps, 40);
  EXPECT_EQ(frames, summary.steps + 1);
  EXPECT_EQ(summary.terminated, summary.steps < 40);
  EXPECT_NE(heights.front(), heights.back());  // the hopper moved
  double terms = 0.0;
  for (double t : summary.terms) terms += t;
  EXPECT_NEAR(terms, summary.total_reward, 1e-9);

  // Same stream, same episode; another cell, another initial state.
  const EpisodeSummary again = play_episode(*robot, feet, policy, team.data(), options, nullptr);
  EXPECT_EQ(again.total_reward, summary.total_reward);
  options.cell = 6;
  const EpisodeSummary other = play_episode(*robot, feet, policy, team.data(), options, nullptr);
  EXPECT_NE(other.total_reward, summary.total_reward);
}

TEST(SceneRendererTest, ImagesShowTheStateAndChangeWhenItMoves) {
  auto robot = make_robot("ant");
  OffscreenContext context(96, 64);
  SceneRenderer renderer(robot->model(), 96, 64);
  DataPtr d = robot->make_data();
  Rng rng = Rng::stream(1, Purpose::kEvaluation, 0, 0);
  robot->reset(d.get(), rng);
  std::vector<std::uint8_t> a(96 * 64 * 3), b(a.size());
  renderer.render(d.get(), a.data());
  // Not a blank frame: many distinct colours.
  std::vector<int> seen(256, 0);
  for (std::size_t i = 0; i < a.size(); i += 3) seen[a[i]] = 1;
  EXPECT_GT(std::count(seen.begin(), seen.end(), 1), 20);
  // Tilt the torso and lift the hips: the picture changes.
  const mjModel* m = robot->model();
  for (int j = 7; j < m->nq; ++j) d->qpos[j] += 0.5;
  mj_forward(m, d.get());
  renderer.render(d.get(), b.data());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) changed += a[i] != b[i];
  EXPECT_GT(changed, a.size() / 100);
}

TEST(EpisodeVideoTest, RendersOneFramePerStateAndTheyDiffer) {
  TempDir tmp;
  auto robot = make_robot("halfcheetah");
  const Descriptor feet = make_descriptor(*robot, parse_descriptor_kind("feet_contact"));
  const std::vector<std::size_t> hidden = {16, 16};
  TeamPolicy policy(robot->model(), agent_views(*robot, false, ""), hidden);
  const std::vector<Gene> team = random_team(policy, hidden, 4);
  EpisodeOptions episode;
  episode.length = 12;
  episode.seed = 2;
  EpisodeVideoOptions video;
  video.output.video_path = (tmp.path() / "elite.mp4").string();
  video.output.frames_dir = (tmp.path() / "frames").string();
  video.output.width = 80;
  video.output.height = 60;
  const EpisodeSummary summary = render_episode(*robot, feet, policy, team.data(), episode, video);
  EXPECT_EQ(summary.steps, 12);  // halfcheetah never terminates
  const std::vector<fs::path> frames = pngs_in(video.output.frames_dir);
  ASSERT_EQ(frames.size(), 13u);
  EXPECT_EQ(ffprobe_frames(video.output.video_path), 13);
  EXPECT_NE(read_file(frames.front()), read_file(frames.back()));
  int distinct = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    distinct += read_file(frames[i]) != read_file(frames[i - 1]);
  }
  EXPECT_GE(distinct, 10);
}

// Render plays training's episode: Ant with observed contact forces (the first observation
// reads cfrc_ext of the reset state) gives the evaluator's return and descriptor bit for bit,
// and the first frame's cfrc_ext is the reset state's.
TEST(EpisodePlayerTest, EqualsTheEvaluatorWithContactForcesObserved) {
  RobotTaskOptions o;
  o.robot = "ant";
  o.single_agent = true;
  o.episode_length = 50;
  o.hidden = {8};
  o.threads = 1;
  o.robot_options.contact_forces = true;
  for (DescriptorKind kind : descriptor_table()) {
    o.descriptor = kind;
    RobotTask task(o);
    TeamBatch teams(task.spec().layout, 2);
    task.initialise(&teams, 3);
    const EpisodeResults trained = task.evaluate_episodes(teams, {6, 8}, 9, 2);
    TeamPolicy policy(task.robot().model(), task.views(), o.hidden);
    const mjModel* m = task.robot().model();
    for (std::size_t t = 0; t < 2; ++t) {
      for (std::uint64_t e = 0; e < 2; ++e) {
        EpisodeOptions options;
        options.length = 50;
        options.seed = 9;
        options.cell = t == 0 ? 6 : 8;
        options.episode = e;
        bool first_frame_valid = false;
        const EpisodeSummary played =
            play_episode(task.robot(), task.descriptor(), policy, teams.team(t), options,
                         [&](const mjData* d, int step) {
                           if (step != 0) return;
                           DataPtr copy = task.robot().make_data();
                           mj_copyData(copy.get(), m, d);
                           mj_rnePostConstraint(m, copy.get());
                           first_frame_valid =
                               std::equal(d->cfrc_ext, d->cfrc_ext + 6 * m->nbody, copy->cfrc_ext);
                         });
        EXPECT_TRUE(first_frame_valid);
        EXPECT_EQ(played.total_reward, trained.episode_fitness(t, e));
        EXPECT_EQ(played.steps, trained.length[t * 2 + e]);
        ASSERT_EQ(played.descriptor.size(), task.descriptor().dim());
        for (std::size_t k = 0; k < played.descriptor.size(); ++k) {
          EXPECT_EQ(played.descriptor[k], trained.episode_descriptor(t, e)[k]);
        }
      }
    }
  }
}

}  // namespace
}  // namespace mixme
