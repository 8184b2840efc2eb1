#include "mixme/render/scene_renderer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace mixme {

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
  camera_.distance = camera.distance > 0.0 ? camera.distance : 2.5 * model_->stat.extent;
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
  mjv_updateScene(model_, const_cast<mjData*>(d), &option_, nullptr, &camera_, mjCAT_ALL,
                  &scene_);
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb + y * row, bottom_up_.data() + (height_ - 1 - y) * row, row);
  }
}

}  // namespace mixme
