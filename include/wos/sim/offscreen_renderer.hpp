#pragma once
/// @file offscreen_renderer.hpp
/// Headless offscreen rendering of a simulation with MuJoCo's renderer on an EGL surfaceless
/// context (Mesa's CPU renderer works; no X server or GPU needed), for snapshots like the paper's
/// Fig. 12-13 and video frames. The frame size is the model's <visual><global offwidth
/// offheight>.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// Where the free camera looks from.
struct CameraView {
  Vec3 lookAt = Vec3::Zero();  ///< point looked at [m]
  double distance = 3.5;       ///< from the look-at point [m]
  double azimuth = 135.0;      ///< [deg], MuJoCo's convention
  double elevation = -25.0;    ///< [deg]
};

/// An EGL context with MuJoCo's rendering state for one model.
class OffscreenRenderer {
 public:
  /// Creates the EGL context and the rendering context of `model`; throws std::runtime_error if
  /// EGL or OpenGL is unavailable.
  explicit OffscreenRenderer(const mjModel* model);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Frame width [px].
  int width() const { return width_; }
  /// Frame height [px].
  int height() const { return height_; }
  /// Renders the state `data` seen from `view` into rgb (width x height x 3, top row first).
  void render(const mjData* data, const CameraView& view, std::vector<std::uint8_t>& rgb);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const mjModel* model_;
  int width_ = 0, height_ = 0;
};

/// Writes an RGB image (top row first) as PNG; throws std::runtime_error on failure.
void writePng(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace wos::sim
