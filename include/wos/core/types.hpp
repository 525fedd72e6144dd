#pragma once
/// @file types.hpp
/// Vocabulary types shared by every wos module. SI units: lengths [m], angles [rad], times [s];
/// the world frame has z up, yaw measured counter-clockwise about z.

#include <Eigen/Core>
#include <string_view>

namespace wos {

/// A planar point or vector in the world frame [m].
using Vec2 = Eigen::Vector2d;
/// A point or vector in the world frame [m].
using Vec3 = Eigen::Vector3d;

/// Which foot a footstep belongs to.
enum class Foot { Left, Right };

/// The other foot.
constexpr Foot other(Foot f) {
  return f == Foot::Left ? Foot::Right : Foot::Left;
}
/// "L" or "R", as in the paper's vertex identity.
constexpr std::string_view toString(Foot f) {
  return f == Foot::Left ? "L" : "R";
}

/// A footstep pose f = (x, y, z, theta) of the paper (Sec. 3.1): the representative point (centre
/// of the sole) [m] and the yaw of the foot [rad]. Roll and pitch are zero in a world of stairs.
struct Footstep {
  Foot foot = Foot::Left;        ///< which foot stands here
  Vec3 position = Vec3::Zero();  ///< representative point p_f [m]
  double theta = 0.0;            ///< yaw theta_f [rad]

  /// The planar part of the representative point [m].
  Vec2 xy() const { return position.head<2>(); }
};

/// A stance (f_swg, f_sup) of the paper (Sec. 3.1): both feet on the ground in double support,
/// after which the swing foot leaves f_swg while the support foot stays at f_sup.
struct Stance {
  Footstep swing;    ///< f_swg: the foot that moves next
  Footstep support;  ///< f_sup: the foot that stays

  /// Midpoint m between the two feet [m].
  Vec3 midpoint() const { return 0.5 * (swing.position + support.position); }
};

/// The rectangular sole of a foot: footprint of a footstep, centred on its representative point.
struct FootGeometry {
  double length = 0.25;  ///< along the foot's sagittal axis [m] (HRP-4 sole: 0.25 m)
  double width = 0.13;   ///< across it [m] (HRP-4 sole: 0.13 m)
};

/// Gravity acceleration g [m/s^2].
inline constexpr double kGravity = 9.81;

}  // namespace wos
