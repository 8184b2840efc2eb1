#include "mixme/render/offscreen_context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace mixme {

OffscreenContext::OffscreenContext(int width, int height)
    : width_(width), height_(height), buffer_(static_cast<std::size_t>(width) * height * 4) {
  if (width <= 0 || height <= 0) {
    throw std::runtime_error("offscreen context needs a positive size, got " +
                             std::to_string(width) + "x" + std::to_string(height));
  }
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (ctx == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
  context_ = ctx;
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                             std::to_string(height));
  }
}

OffscreenContext::~OffscreenContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

}  // namespace mixme
