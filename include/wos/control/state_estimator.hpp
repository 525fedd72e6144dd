#pragma once
/// @file state_estimator.hpp
/// Feedback for gait generation and kinematic control (paper Sec. 3.1, 3.4): an estimate of the
/// robot's configuration and velocity, from which direct kinematics gives the CoM and the feet.
/// The off-line pipeline's implementation reads the simulator's state; the on-line case plugs
/// localization in here.

#include <Eigen/Core>

#include "wos/core/types.hpp"

namespace wos::control {

/// An estimate of the robot's state at one instant.
struct RobotStateEstimate {
  double time = 0.0;                ///< [s]
  Eigen::VectorXd q;                ///< generalised coordinates (nq), see KinematicModel
  Eigen::VectorXd v;                ///< generalised velocity (nv)
  Vec3 com = Vec3::Zero();          ///< CoM position p_c_hat [m]
  Vec3 comVelocity = Vec3::Zero();  ///< CoM velocity [m/s]
};

/// Source of the state estimate.
class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// Refreshes `out` (sized once by the implementation; no allocation after the first call).
  virtual void estimate(RobotStateEstimate& out) = 0;
};

}  // namespace wos::control
