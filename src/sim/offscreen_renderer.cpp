#include "wos/sim/offscreen_renderer.hpp"

#include "wos/core/output_file.hpp"

#include <mujoco/mujoco.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <cairo.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace wos::sim {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext rcontext;
  bool mujocoReady = false;
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model)
    : impl_(std::make_unique<Impl>()), model_(model) {
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) throw std::runtime_error("EGL: no eglGetPlatformDisplayEXT");
  impl_->display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, nullptr, nullptr)) {
    throw std::runtime_error("EGL: cannot initialise the surfaceless display");
  }
  const EGLint config[] = {EGL_RED_SIZE,
                           8,
                           EGL_GREEN_SIZE,
                           8,
                           EGL_BLUE_SIZE,
                           8,
                           EGL_ALPHA_SIZE,
                           8,
                           EGL_DEPTH_SIZE,
                           24,
                           EGL_STENCIL_SIZE,
                           8,
                           EGL_COLOR_BUFFER_TYPE,
                           EGL_RGB_BUFFER,
                           EGL_SURFACE_TYPE,
                           EGL_PBUFFER_BIT,
                           EGL_RENDERABLE_TYPE,
                           EGL_OPENGL_BIT,
                           EGL_NONE};
  EGLConfig chosen;
  EGLint count = 0;
  if (!eglChooseConfig(impl_->display, config, &chosen, 1, &count) || count < 1) {
    throw std::runtime_error("EGL: no suitable configuration");
  }
  eglBindAPI(EGL_OPENGL_API);
  impl_->context = eglCreateContext(impl_->display, chosen, EGL_NO_CONTEXT, nullptr);
  if (impl_->context == EGL_NO_CONTEXT ||
      !eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    throw std::runtime_error("EGL: cannot create or bind the OpenGL context");
  }
  mjv_defaultScene(&impl_->scene);
  mjv_defaultCamera(&impl_->camera);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->rcontext);
  // Room for every geom of the model (a world from a terrain map may have thousands of boxes)
  // plus the decorations.
  mjv_makeScene(model, &impl_->scene, std::max(2000, model->ngeom + 1000));
  mjr_makeContext(model, &impl_->rcontext, mjFONTSCALE_100);
  impl_->mujocoReady = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->rcontext);
  width_ = model->vis.global.offwidth;
  height_ = model->vis.global.offheight;
}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_->mujocoReady) {
    mjr_freeContext(&impl_->rcontext);
    mjv_freeScene(&impl_->scene);
  }
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    // The display is left initialised (no eglTerminate): EGL displays are per-process singletons
    // that the next renderer re-initialises, and terminating it unloads Mesa's driver, after which
    // its blocks still held at exit cannot be attributed to it (LeakSanitizer reports them as
    // leaks of an "<unknown module>").
  }
}

void OffscreenRenderer::render(const mjData* data, const CameraView& view,
                               std::vector<std::uint8_t>& rgb) {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context);
  impl_->camera.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) impl_->camera.lookat[k] = view.lookAt(k);
  impl_->camera.distance = view.distance;
  impl_->camera.azimuth = view.azimuth;
  impl_->camera.elevation = view.elevation;
  // mjv_updateScene does not modify the data it reads.
  mjv_updateScene(model_, const_cast<mjData*>(data), &impl_->option, nullptr, &impl_->camera,
                  mjCAT_ALL, &impl_->scene);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &impl_->scene, &impl_->rcontext);
  std::vector<std::uint8_t> flipped(static_cast<std::size_t>(width_) * height_ * 3);
  mjr_readPixels(flipped.data(), nullptr, viewport, &impl_->rcontext);
  rgb.resize(flipped.size());
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {  // OpenGL's first row is the bottom one
    std::memcpy(rgb.data() + row * static_cast<std::size_t>(y),
                flipped.data() + row * static_cast<std::size_t>(height_ - 1 - y), row);
  }
}

void writePng(const std::string& path, const std::vector<std::uint8_t>& rgb, int width,
              int height) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  unsigned char* dst = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < height; ++y) {
    auto* px = reinterpret_cast<std::uint32_t*>(dst + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
      px[x] = (std::uint32_t{rgb[i]} << 16) | (std::uint32_t{rgb[i + 1]} << 8) | rgb[i + 2];
    }
  }
  cairo_surface_mark_dirty(s);
  OutputFile file(path, "snapshot");
  const cairo_status_t status = cairo_surface_write_to_png(s, file.temporaryPath().c_str());
  cairo_surface_destroy(s);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write " + path);
  file.commit();
}

}  // namespace wos::sim
