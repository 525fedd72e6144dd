#pragma once
/// @file heightfield_raycast.hpp
/// Synthetic depth images of a known elevation map: casts each pixel's ray against the 2.5D
/// heightfield (every cell a solid column up to its height) and adds structured-light noise. Used
/// to test and benchmark the mapper independently of the physics simulator's renderer.

#include <random>

#include "wos/perception/depth_camera.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos::perception {

/// Distance along the unit direction `dir` from `origin` to the first hit of the heightfield [m],
/// or NaN if nothing is hit within maxRange. Unknown cells and holes are not hit.
double castRay(const ElevationMap& map, const Vec3& origin, const Vec3& dir, double maxRange);

/// Renders a depth image (depth along the optical axis [m]) of `map` from `pose`; if `rng` is
/// given, adds Gaussian axial noise with the model's sigma. `out` is resized to the intrinsics.
void renderDepth(const ElevationMap& map, const CameraIntrinsics& K, const CameraPose& pose,
                 DepthImage& out, const StructuredLightNoise* noise = nullptr,
                 std::mt19937_64* rng = nullptr);

/// The optical-frame pose of a camera at `position` looking along world yaw `yaw` [rad], pitched
/// down by `pitch` [rad] (optical z forward, x right, y down).
CameraPose lookingPose(const Vec3& position, double yaw, double pitch);

}  // namespace wos::perception
