#pragma once
/// @file depth_camera.hpp
/// The head-mounted depth camera of the paper (assumption A2) as a sensor model: pinhole
/// intrinsics, a depth image, a structured-light noise model, and the conversion of a depth image
/// into a world-frame point cloud with per-point height variance (the input of Elevation Mapping,
/// Fankhauser et al. 2018, the paper's ref. 28).
///
/// Frames: the optical frame has x right, y down, z forward (along the optical axis). A pose maps
/// optical-frame coordinates into the world frame: p_w = R p_c + t.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <random>
#include <vector>

#include "wos/core/types.hpp"

namespace wos::perception {

/// Pinhole intrinsics of a depth camera.
struct CameraIntrinsics {
  int width = 160;        ///< image width [px]
  int height = 120;       ///< image height [px]
  double fx = 0, fy = 0;  ///< focal lengths [px]
  double cx = 0, cy = 0;  ///< principal point [px]
  double minRange = 0.3;  ///< closest valid depth [m]
  double maxRange = 4.0;  ///< farthest valid depth [m]

  /// Square pixels and a centred principal point from the vertical field of view [rad].
  static CameraIntrinsics fromVerticalFov(int width, int height, double fovy, double minRange = 0.3,
                                          double maxRange = 4.0);
  /// Unit-depth ray (x/z, y/z, 1) of pixel (u, v) in the optical frame.
  Eigen::Vector3d ray(int u, int v) const {
    return {(u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1.0};
  }
};

/// A rigid pose of the optical frame in the world: p_world = rotation * p_optical + translation.
struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< optical -> world rotation
  Vec3 translation = Vec3::Zero();                         ///< optical centre in the world [m]
};

/// A depth image: depth along the optical axis [m] per pixel, row-major; NaN or 0 = no return.
struct DepthImage {
  int width = 0;             ///< [px]
  int height = 0;            ///< [px]
  std::vector<float> depth;  ///< width * height values [m]
  /// Depth at pixel (u, v) [m].
  float at(int u, int v) const { return depth[static_cast<std::size_t>(v) * width + u]; }
};

/// Depth noise of a structured-light sensor (Nguyen, Izadi, Lovell 2012, Kinect): the axial
/// standard deviation grows quadratically with depth, sigma_z(d) = a + b (d - d0)^2, and the
/// lateral one linearly, sigma_l(d) = c d.
struct StructuredLightNoise {
  double a = 0.0012;  ///< axial sigma at d0 [m]
  double b = 0.0019;  ///< quadratic growth [1/m]
  double d0 = 0.4;    ///< depth of minimum noise [m]
  double c = 0.0012;  ///< lateral sigma per metre of depth [-] (~0.8 px at 580 px focal length)

  /// Axial standard deviation at depth d [m].
  double axialSigma(double d) const { return a + b * (d - d0) * (d - d0); }
  /// Lateral standard deviation at depth d [m].
  double lateralSigma(double d) const { return c * d; }
};

/// Adds the structured-light axial noise to a noise-free depth image in place: each valid pixel
/// (finite, > 0) gets d + sigma_z(d) n, n ~ N(0, 1) drawn from `rng`; pixels without a return
/// (NaN or 0) are left as they are. The lateral noise (sigma_l, well below a pixel at these focal
/// lengths) is not sampled; depthToPointCloud accounts for it in the height variance.
/// Allocation-free.
void applyDepthNoise(DepthImage& image, const StructuredLightNoise& noise, std::mt19937_64& rng);

/// A world-frame point cloud with the variance of each point's height.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< [m]
  std::vector<float> heightVariance;    ///< sigma_h^2 of each point [m^2]
  /// Removes all points, keeping the memory.
  void clear() {
    points.clear();
    heightVariance.clear();
  }
};

/// Converts a depth image into a world-frame cloud: each valid pixel (within the range limits)
/// becomes a point; its height variance propagates the axial and lateral noise through the camera
/// rotation (sigma_h^2 = J Sigma_sensor J^T for the z row). `out` keeps its capacity: no allocation
/// once it has grown to the image size.
void depthToPointCloud(const DepthImage& image, const CameraIntrinsics& K, const CameraPose& pose,
                       const StructuredLightNoise& noise, PointCloud& out);

}  // namespace wos::perception
