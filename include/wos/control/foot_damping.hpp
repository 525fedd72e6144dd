#pragma once
/// @file foot_damping.hpp
/// Foot damping control (an ankle admittance): the roll and pitch commands of each ankle are
/// offset from the kinematic controller's so that the measured ground-reaction moment about the
/// sole centre follows a reference moment, i.e. the measured centre of pressure (CoP) of the foot
/// follows a reference CoP; with the reference inside the sole, a sole that touches down on an
/// edge rotates until it lies flat instead of being held tilted by stiff ankle servos.
///
/// Per foot and axis (roll about the sole's x axis, pitch about its y axis), with the moment
/// tau = (tau_x, tau_y) of the ground on the foot about the sole centre, in the sole frame [N m]:
///
///   loaded foot:   d(delta)/dt = (tau - tau_ref) / D - delta / T
///   unloaded foot: d(delta)/dt = -k_level (phi, theta)
///
/// where (phi, theta) are the measured roll and pitch of the sole in the air (its tilt with
/// respect to the horizontal; the kinematic controller commands a flat sole, but the compliant
/// support leg leans the whole robot by a few hundredths of a radian), so that the swing sole
/// touches down flat; k_level [1/s] is the levelling gain.
///
/// delta [rad] is added to the ankle joint command (a positive moment about +x or +y is complied
/// with by rotating the foot about the same axis), D [N m s/rad] is the damping and T [s] the
/// time constant that returns the offset to zero. |delta| is bounded. The reference moment of a
/// desired CoP (x_p, y_p) in the sole frame under the vertical force f_z is
/// tau_ref = (y_p f_z, -x_p f_z).

#include <array>

#include "wos/core/types.hpp"

namespace wos::control {

/// Gains of the foot damping control.
struct FootDampingSettings {
  double rollDamping = 150.0;   ///< D of the roll axis [N m s/rad]
  double pitchDamping = 300.0;  ///< D of the pitch axis [N m s/rad]
  double recoveryTime = 1.0;    ///< T: return of the offset on a loaded foot [s]
  double levelGain = 20.0;      ///< k_level: levelling of a sole in the air [1/s]
  double maxOffset = 0.2;       ///< bound on |delta| per axis [rad]
};

/// The foot damping controller of both feet (index 0: left, 1: right). Allocation-free.
class FootDamping {
 public:
  /// A controller with the given gains and zero offsets.
  explicit FootDamping(const FootDampingSettings& settings = {}) : settings_(settings) {}

  /// Advances a loaded foot `foot` by dt [s]: `moment` is the measured tau and `reference`
  /// tau_ref (sole frame, x: roll, y: pitch) [N m].
  void updateLoaded(int foot, const Vec2& moment, const Vec2& reference, double dt);
  /// Advances a foot in the air by dt [s]: `tilt` is its measured sole roll and pitch [rad].
  void updateFree(int foot, const Vec2& tilt, double dt);
  /// Resets both offsets and rates to zero.
  void reset();
  /// The offset delta (x: roll, y: pitch) of a foot's ankle command [rad].
  const Vec2& offset(int foot) const { return offset_[static_cast<std::size_t>(foot)]; }
  /// Its rate d(delta)/dt [rad/s] (for the velocity command).
  const Vec2& rate(int foot) const { return rate_[static_cast<std::size_t>(foot)]; }
  /// The gains.
  const FootDampingSettings& settings() const { return settings_; }

  /// tau_ref of a desired CoP `cop` (sole frame) [m] under the vertical force fz [N].
  static Vec2 referenceMoment(const Vec2& cop, double fz) { return {cop.y() * fz, -cop.x() * fz}; }

 private:
  void integrate(int foot, const Vec2& rate, double dt);

  FootDampingSettings settings_;
  std::array<Vec2, 2> offset_{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> rate_{Vec2::Zero(), Vec2::Zero()};
};

}  // namespace wos::control
