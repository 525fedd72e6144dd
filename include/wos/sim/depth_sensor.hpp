#pragma once
/// @file depth_sensor.hpp
/// The head-mounted depth camera of the paper (assumption A2) in the simulated world: one MuJoCo
/// ray per pixel against the world's geoms (geom group 0: patches, ground, moving obstacles); the
/// robot's own geoms are in group 1 (data/robots/hrp4like.xml) and never hit.
/// The image is noise-free; perception::applyDepthNoise adds the structured-light noise.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// The geom group of the world (patches, ground, moving obstacles): the only one the rays see.
inline constexpr int kWorldGeomGroup = 0;
/// The geom group of the robot's own geoms (skipped by the rays, drawn by the renderer).
inline constexpr int kRobotGeomGroup = 1;

/// The head-mounted depth camera (assumption A2) simulated by MuJoCo ray casting (mj_ray against
/// the world's geoms only; the robot's own geoms are excluded by geom group).
class DepthSensor {
 public:
  /// A sensor at the model camera `cameraName` (e.g. "head_camera") producing width x height
  /// images with the camera's fovy; ranges [m]. Throws std::runtime_error if the camera does not
  /// exist, if a size or range is invalid, or if a robot geom is in the world's geom group.
  DepthSensor(const Simulation& sim, const std::string& cameraName, int width, int height,
              double minRange = 0.3, double maxRange = 4.0);

  /// Ray-casts the current state: depth along the optical axis [m] per pixel, row-major, top
  /// row first, NaN where nothing is hit within range. `out` must hold width*height floats.
  /// Allocation-free. The image is cut into tiles of kTile x kTile pixels; each tile's rays are
  /// cast (MuJoCo's mju_rayGeom, the per-geom test of mj_ray) only against the world geoms that
  /// intersect the tile's view pyramid between depth 0 and maxRange (a geom closer than minRange
  /// still occludes); the result is bit-identical to captureReference. Uses scratch memory of the
  /// sensor: not for concurrent calls on one sensor.
  void capture(const Simulation& sim, float* out) const;
  /// The same image from one plain mj_ray per pixel (world geom group only), without culling:
  /// the reference capture checks against; slower. Allocation-free.
  void captureReference(const Simulation& sim, float* out) const;
  /// True pose of the optical frame (x right, y down, z forward) in the world: p_w = R p_c + t.
  void opticalPose(const Simulation& sim, Eigen::Matrix3d& rotation,
                   Eigen::Vector3d& translation) const;

  /// Image width [px].
  int width() const { return width_; }
  /// Image height [px].
  int height() const { return height_; }
  /// Horizontal focal length [px].
  double fx() const { return fx_; }
  /// Vertical focal length [px].
  double fy() const { return fy_; }
  /// Principal point, x [px].
  double cx() const { return cx_; }
  /// Principal point, y [px].
  double cy() const { return cy_; }
  /// Closest valid depth [m].
  double minRange() const { return minRange_; }
  /// Farthest valid depth [m].
  double maxRange() const { return maxRange_; }
  /// Vertical field of view of the model camera [rad].
  double fovy() const { return fovy_; }
  /// The model camera's id.
  int cameraId() const { return camera_; }
  /// Number of geoms the rays can hit (the world's geom group, visible).
  int worldGeomCount() const { return static_cast<int>(worldGeoms_.size()); }

  /// Side of the culling tiles [px].
  static constexpr int kTile = 16;

 private:
  int camera_ = -1;
  int width_ = 0, height_ = 0;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
  double minRange_ = 0.3, maxRange_ = 4.0;
  double fovy_ = 0;
  // Unit-depth ray of each pixel in the optical frame, (x/z, y/z), precomputed (2 per pixel).
  std::vector<double> rays_;
  // The geoms the rays can hit (world group, visible), and whether each is culled as a box (else
  // by its bounding sphere; planes never).
  std::vector<int> worldGeoms_;
  std::vector<int> cullKind_;  // per world geom: 0 box, 1 bounding sphere, 2 never culled
  // Scratch of capture (sized at construction): per world geom its centre and its half-axes
  // (3 x 3) in the optical frame, and the candidates of the current tile.
  mutable std::vector<Eigen::Vector3d> centre_;
  mutable std::vector<Eigen::Matrix3d> halfAxes_;
  mutable std::vector<int> candidates_;
};

}  // namespace wos::sim
