#pragma once
/// @file simulator_state_estimator.hpp
/// The off-line pipeline's state estimator (paper Sec. 3.4 with perfect localization): reads the
/// simulator's configuration and velocity, and obtains the CoM and its velocity by direct
/// kinematics (p_c(q), J_c(q) v) on a kinematic model of its own.

#include "wos/control/state_estimator.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// Ground-truth state estimate read from a Simulation.
class SimulatorStateEstimator final : public control::StateEstimator {
 public:
  /// Reads `sim` (not owned; must outlive this object).
  explicit SimulatorStateEstimator(const Simulation& sim);
  /// Copies time, q, v; computes the CoM position and velocity from them.
  void estimate(control::RobotStateEstimate& out) override;

 private:
  const Simulation& sim_;
  MujocoKinematicModel kinematics_;
  Eigen::MatrixXd comJacobian_;
};

}  // namespace wos::sim
