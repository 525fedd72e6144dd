#pragma once
/// @file swing_trajectory.hpp
/// The deformable swing-foot trajectory of the paper (Sec. 3.2.3, Procedure 2, footnote 7): a
/// polynomial from footstep f^a to footstep f^b whose apex height h is the deformation parameter.
///
/// With the normalised phase tau = t / T_ss in [0, 1] of the single-support phase and the
/// rest-to-rest quintic s(u) = 10 u^3 - 15 u^4 + 6 u^5:
///   horizontal progress sigma(tau) = s(clamp((tau - tau_v) / (1 - 2 tau_v), 0, 1))
///   p_xy(tau)  = p_xy^a + sigma(tau) (p_xy^b - p_xy^a)
///   theta(tau) = anglin(theta^a, theta^b, sigma(tau))
///   z(tau)     = z^a + (z_top - z^a) s(2 tau)                for tau <= 1/2 (lift),
///                z_top + (z^b - z_top) s(2 tau - 1)          for tau >= 1/2 (descent),
///   z_top      = max(z^a, z^b) + h.
/// So the foot rises vertically for the first tau_v = 0.15 of the swing (the vertical lift-off
/// phase) and descends vertically for the last tau_v (the touch-down phase), with its toe and heel
/// away from the edges of the patches it leaves and lands on; the apex h is the clearance above
/// the higher of the two footsteps, reached at mid-swing. Position, velocity and acceleration are
/// continuous, and zero at lift-off and touch-down. z = base(tau) + h bump(tau) is linear in h, and
/// unimodal in tau (bump rises from 0 to 1 on [0, 1/2] and falls back on [1/2, 1]).
///
/// Conservative with respect to the shape used before (z = z^a + s(tau)(z^b - z^a) +
/// h 64 tau^3 (1 - tau)^3 with p_xy and theta following s(tau)): at every horizontal progress and
/// for every h >= 0 this sole is at least as high (s(2 tau) >= 64 tau^3 (1 - tau)^3 on [0, 1/2],
/// and sigma lags s before mid-swing and leads it after), so a swing checked collision-free with
/// that shape is collision-free with this one. During the following double-support phase (T_ds)
/// the foot rests at f^b.

#include "wos/core/types.hpp"

namespace wos {

/// Pose of the swing foot at one instant, with its time derivatives.
struct SwingSample {
  Vec3 position = Vec3::Zero();      ///< representative point [m]
  double theta = 0.0;                ///< yaw [rad]
  Vec3 velocity = Vec3::Zero();      ///< [m/s]
  double thetaRate = 0.0;            ///< [rad/s]
  Vec3 acceleration = Vec3::Zero();  ///< [m/s^2]
};

/// One step phi^j of a plan: the swing foot goes from f^j to f^(j+2) while the other foot supports.
struct SwingTrajectory {
  Footstep from;            ///< f^j, where the swing foot lifts off
  Footstep to;              ///< f^(j+2), where it lands
  double apexHeight = 0.0;  ///< h: clearance of the sole above the higher of f^j, f^(j+2) [m]
  double singleSupportDuration = 0.6;  ///< T_ss [s]
  double doubleSupportDuration = 0.4;  ///< T_ds [s]

  /// Fraction tau_v of the swing, at each end, during which the foot moves only vertically.
  static constexpr double kVerticalPhase = 0.15;
  /// Largest d sigma / d tau: 15/8 / (1 - 2 tau_v) (for bounding the sole's travel per phase).
  static constexpr double kMaxProgressRate = 1.875 / (1.0 - 2.0 * kVerticalPhase);

  /// Total duration T_s = T_ss + T_ds [s].
  double duration() const { return singleSupportDuration + doubleSupportDuration; }
  /// The pose at normalised swing phase tau in [0, 1] (clamped); derivatives are w.r.t. time.
  SwingSample atPhase(double tau) const;
  /// The pose at time t [s] from the start of the step (foot at rest at `to` after T_ss).
  SwingSample at(double t) const;

  /// sigma(tau): horizontal (and yaw) progress from f^a (0) to f^b (1).
  static double horizontalProgress(double tau);
  /// bump(tau) in [0, 1]: z = base + h bump, 1 at mid-swing.
  static double bump(double tau);
  /// base(tau): the sole's height for h = 0 (rises to max(z^a, z^b), then goes to z^b) [m].
  static double base(double tau, double za, double zb);
};

/// The rest-to-rest quintic s(tau) and its first two derivatives w.r.t. tau.
struct TimeScaling {
  double s, ds, dds;  ///< s, ds/dtau, d2s/dtau2
};
/// Evaluates the quintic time scaling at tau in [0, 1].
TimeScaling quinticScaling(double tau);

}  // namespace wos
