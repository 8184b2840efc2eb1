#include "mixme/render/episode_video.h"

#include <vector>

#include "mixme/render/offscreen_context.h"

namespace mixme {

EpisodeSummary render_episode(const Robot& robot, const Descriptor& descriptor, TeamPolicy& policy,
                              const Gene* team, const EpisodeOptions& episode,
                              EpisodeVideoOptions video) {
  if (video.output.fps <= 0.0) video.output.fps = 1.0 / robot.dt();
  const int width = video.output.width;
  const int height = video.output.height;
  VideoEncoder encoder(video.output);  // validates the output options first
  OffscreenContext context(width, height);
  SceneRenderer renderer(robot.model(), width, height, video.camera);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
  EpisodeSummary summary =  // not const: returned by move
      play_episode(robot, descriptor, policy, team, episode, [&](const mjData* d, int) {
        renderer.render(d, rgb.data());
        encoder.add_frame(rgb.data());
      });
  encoder.finish();
  return summary;
}

}  // namespace mixme
