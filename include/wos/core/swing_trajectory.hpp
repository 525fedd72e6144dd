#pragma once
/// @file swing_trajectory.hpp
/// The deformable swing-foot trajectory of the paper (Sec. 3.2.3, Procedure 2, footnote 7): a
/// polynomial from footstep f^a to footstep f^b whose apex height h is the deformation parameter.
///
/// With the normalised phase tau = t / T_ss in [0, 1] of the single-support phase:
///   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5                      (rest-to-rest quintic)
///   p_xy(tau) = p_xy^a + s(tau) (p_xy^b - p_xy^a)
///   z(tau)    = z^a + s(tau) (z^b - z^a) + h * 64 tau^3 (1 - tau)^3
///   theta(tau)= anglin(theta^a, theta^b, s(tau))
/// so position, velocity and acceleration are continuous, zero velocity and acceleration at
/// lift-off and touch-down, and the bump reaches h above the straight segment at mid-swing. During
/// the following double-support phase (T_ds) the foot rests at f^b.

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
  double apexHeight = 0.0;  ///< h: bump height above the straight segment at mid-swing [m]
  double singleSupportDuration = 0.6;  ///< T_ss [s]
  double doubleSupportDuration = 0.4;  ///< T_ds [s]

  /// Total duration T_s = T_ss + T_ds [s].
  double duration() const { return singleSupportDuration + doubleSupportDuration; }
  /// The pose at normalised swing phase tau in [0, 1] (clamped); derivatives are w.r.t. time.
  SwingSample atPhase(double tau) const;
  /// The pose at time t [s] from the start of the step (foot at rest at `to` after T_ss).
  SwingSample at(double t) const;
};

/// The rest-to-rest quintic s(tau) and its first two derivatives w.r.t. tau.
struct TimeScaling {
  double s, ds, dds;  ///< s, ds/dtau, d2s/dtau2
};
/// Evaluates the quintic time scaling at tau in [0, 1].
TimeScaling quinticScaling(double tau);

}  // namespace wos
