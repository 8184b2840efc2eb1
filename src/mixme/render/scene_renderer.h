#pragma once
// Draws a MuJoCo model's state into RGB images with MuJoCo's own renderer (mjv_ scene,
// mjr_ context) on the offscreen framebuffer. Needs a current GL context (OffscreenContext)
// for its whole lifetime.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

namespace mixme {

struct CameraOptions {
  int track_body = 1;        // body the camera follows (1 = the robot's root body)
  double distance = 0.0;     // 0 = 3 x the radius of the robot around the tracked body
  double azimuth = 90.0;     // degrees; 90 looks at the x-z plane the 2-D robots move in
  double elevation = -15.0;  // degrees
};

class SceneRenderer {
 public:
  // Copies the model (to size its offscreen buffer to width x height) and builds the scene
  // and the GL resources. Throws std::runtime_error if the GL context is too old or missing.
  SceneRenderer(const mjModel* model, int width, int height, const CameraOptions& camera = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // Renders d (data of the model given at construction) into rgb: width x height x 3 bytes,
  // rows top to bottom.
  void render(const mjData* d, std::uint8_t* rgb);

 private:
  mjModel* model_;
  int width_;
  int height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> bottom_up_;
};

}  // namespace mixme
