#pragma once
/// @file gaze.hpp
/// Visual task generation (paper Sec. 4.4): keep the subgoal footstep at the centre of the image.
/// An image-based visual servoing law (Chaumette, Hutchinson, Corke; the paper's ref. 29) for one
/// point feature s = (x, y) in normalised image coordinates, with the rotation-only interaction
/// matrix (the camera translates slowly compared to how fast the neck turns):
///   s_dot = L_w w,  L_w = [ x y   -(1 + x^2)   y ;  1 + y^2   -x y   -x ]
/// With no roll (w_z = 0), w = -lambda L^-1 s drives s to 0 exponentially. The camera angular
/// velocity w (optical frame) is then mapped to the neck pan and tilt rates by the kinematic
/// controller.

#include <optional>

#include "wos/perception/depth_camera.hpp"

namespace wos::perception {

/// Gains and limits of the gaze law.
struct GazeParams {
  double gain = 3.0;     ///< lambda [1/s]
  double maxRate = 1.5;  ///< bound on |w| [rad/s]
};

/// The normalised image coordinates (x, y) = (X/Z, Y/Z) of a world point seen from `pose`;
/// nullopt if the point is behind the camera.
std::optional<Eigen::Vector2d> imageFeature(const CameraPose& pose, const Vec3& point);

/// The camera angular velocity in the optical frame (w_x, w_y, 0) [rad/s] that moves the image of
/// `target` towards the image centre; zero if the target is behind the camera or the interaction
/// matrix is singular.
Eigen::Vector3d gazeAngularVelocity(const CameraPose& pose, const Vec3& target,
                                    const GazeParams& params = {});

}  // namespace wos::perception
