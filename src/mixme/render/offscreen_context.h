#pragma once
// A headless OpenGL context on OSMesa (software rendering, no display). While one exists it
// is current on the creating thread; MuJoCo's mjr_makeContext then loads its GL functions
// through OSMesaGetProcAddress.

#include <cstdint>
#include <vector>

namespace mixme {

class OffscreenContext {
 public:
  // Creates an RGBA context with a depth and stencil buffer of width x height and makes it
  // current. Throws std::runtime_error if OSMesa cannot create or bind it.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void* context_ = nullptr;  // OSMesaContext
  int width_;
  int height_;
  std::vector<std::uint8_t> buffer_;  // the default framebuffer OSMesa draws into
};

}  // namespace mixme
