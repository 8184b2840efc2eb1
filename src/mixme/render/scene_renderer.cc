#include "mixme/render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace mixme {
namespace {

// Radius around the tracked body that holds every geom of the robot (not the floor) in the
// model's initial pose; the default camera distance frames it.
double robot_radius(const mjModel* m, int track_body) {
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  double radius = 0.0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    double dist = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double delta = d->geom_xpos[3 * g + k] - d->xpos[3 * track_body + k];
      dist += delta * delta;
    }
    radius = std::max(radius, std::sqrt(dist) + m->geom_rbound[g]);
  }
  mj_deleteData(d);
  return radius > 0.0 ? radius : m->stat.extent;
}

}  // namespace

SceneRenderer::SceneRenderer(const mjModel* model, int width, int height,
                             const CameraOptions& camera)
    : model_(mj_copyModel(nullptr, model)),
      width_(width),
      height_(height),
      bottom_up_(static_cast<std::size_t>(width) * height * 3) {
  if (model_ == nullptr) throw std::runtime_error("cannot copy the model for rendering");
  model_->vis.global.offwidth = std::max(model_->vis.global.offwidth, width);
  model_->vis.global.offheight = std::max(model_->vis.global.offheight, height);
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, 2000);
  mjr_makeContext(model_, &context_, mjFONTSCALE_100);
  if (context_.offFBO == 0) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    mj_deleteModel(model_);
    throw std::runtime_error("MuJoCo could not create its offscreen framebuffer (no GL context?)");
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  camera_.type = mjCAMERA_TRACKING;
  camera_.trackbodyid = std::clamp(camera.track_body, 0, model_->nbody - 1);
  camera_.distance = camera.distance > 0.0
                         ? camera.distance
                         : std::clamp(3.0 * robot_radius(model_, camera_.trackbodyid), 1.0, 20.0);
  camera_.azimuth = camera.azimuth;
  camera_.elevation = camera.elevation;
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  mj_deleteModel(model_);
}

void SceneRenderer::render(const mjData* d, std::uint8_t* rgb) {
  const mjrRect viewport = {0, 0, width_, height_};
  // mjv_updateScene only reads d; its signature is not const-correct.
  mjv_updateScene(model_, const_cast<mjData*>(d), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb + y * row, bottom_up_.data() + (height_ - 1 - y) * row, row);
  }
}

}  // namespace mixme
