#pragma once
// An elite's episode as a video and/or PNG frames: plays the episode (episode_player.h),
// renders every state offscreen (OSMesa + MuJoCo's renderer) and encodes with ffmpeg.
// Frames = steps taken + 1 (the initial state comes first).

#include "mixme/render/episode_player.h"
#include "mixme/render/scene_renderer.h"
#include "mixme/render/video_encoder.h"

namespace mixme {

struct EpisodeVideoOptions {
  VideoOutput output;  // output.fps <= 0: real time, 1 / robot.dt()
  CameraOptions camera;
};

// Throws InputError for bad output options, std::runtime_error if rendering or ffmpeg fails.
EpisodeSummary render_episode(const Robot& robot, const Descriptor& descriptor, TeamPolicy& policy,
                              const Gene* team, const EpisodeOptions& episode,
                              EpisodeVideoOptions video);

}  // namespace mixme
