#pragma once
/// @file standing.hpp
/// Placing the robot in a stance: feet flat on their footsteps, CoM over a given point, waist
/// upright, knees bent, found by running the whole-body IK on the kinematic model to convergence.

#include <Eigen/Core>

#include "wos/control/kinematic_model.hpp"
#include "wos/control/whole_body_ik.hpp"
#include "wos/core/robot_profile.hpp"
#include "wos/core/types.hpp"

namespace wos::sim {

/// Result of standingConfiguration().
struct StandingResult {
  Eigen::VectorXd q;       ///< the configuration (nq)
  double comError = 0.0;   ///< remaining |p_c - target| [m]
  double footError = 0.0;  ///< remaining largest sole position error [m]
  bool converged = false;  ///< both errors below 1e-4 m
};

/// The robot's nominal joint posture (RobotProfile::nominalPosture: for hrp4like, knees bent and
/// arms slightly out), by name; joints it does not name are zero.
Eigen::VectorXd nominalPosture(const control::KinematicModel& model, const RobotProfile& profile);

/// `s` with the neck joints the whole-body IK drives taken from `profile`
/// (IkSettings::neckYawJoint, neckPitchJoint; -2, none, where the profile names none).
control::IkSettings withNeckJoints(control::IkSettings s, const control::KinematicModel& model,
                                   const RobotProfile& profile);

/// Finds a configuration with the soles at the stance's footsteps (flat, their yaws) and the CoM at
/// `comTarget` [m], the waist upright with the mean of the feet's yaws, the other joints near
/// the profile's nominal posture (nominalPosture), the neck (the profile's) straight.
StandingResult standingConfiguration(control::KinematicModel& model, const Stance& stance,
                                     const Vec3& comTarget, const RobotProfile& profile);

/// The CoM height above the ZMP of IS-MPC's equilibrium, g / eta^2 [m] (0.757 m for eta = 3.6).
inline double comHeightForEta(double eta) {
  return kGravity / (eta * eta);
}

}  // namespace wos::sim
