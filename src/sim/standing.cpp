#include "wos/sim/standing.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>

#include "wos/core/angles.hpp"

namespace wos::sim {

Eigen::VectorXd nominalPosture(const control::KinematicModel& model, const RobotProfile& profile) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.jointCount());
  for (const auto& [name, value] : profile.nominalPosture)
    if (const int i = model.jointIndex(name); i >= 0) q(i) = value;
  return q;
}

control::IkSettings withNeckJoints(control::IkSettings s, const control::KinematicModel& model,
                                   const RobotProfile& profile) {
  s.neckYawJoint = profile.neckYaw.empty() ? -2 : model.jointIndex(profile.neckYaw);
  s.neckPitchJoint = profile.neckPitch.empty() ? -2 : model.jointIndex(profile.neckPitch);
  return s;
}

StandingResult standingConfiguration(control::KinematicModel& model, const Stance& stance,
                                     const Vec3& comTarget, const RobotProfile& profile) {
  const Eigen::VectorXd posture = nominalPosture(model, profile);
  const Footstep& left = stance.swing.foot == Foot::Left ? stance.swing : stance.support;
  const Footstep& right = stance.swing.foot == Foot::Left ? stance.support : stance.swing;
  const double yaw = meanAngle(left.theta, right.theta);

  // Initial guess: waist above the target, upright with the stance's yaw, nominal joints.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q.head<3>() = Vec3(comTarget.x(), comTarget.y(), comTarget.z());
  const Eigen::Quaterniond orientation(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  q(3) = orientation.w();
  q(4) = orientation.x();
  q(5) = orientation.y();
  q(6) = orientation.z();
  q.tail(model.jointCount()) = posture;

  control::IkSettings settings = withNeckJoints({}, model, profile);
  settings.contactGain = 1.0;  // feet in contact converge to their footsteps here
  settings.comGain = 1.0;
  settings.torsoGain = 1.0;
  settings.postureGain = 1.0;
  settings.neckGain = 1.0;
  settings.maxJointRate = 1e9;
  control::WholeBodyIk ik(model, posture, settings);
  control::IkReference ref;
  ref.comPosition = comTarget;
  ref.left.position = left.position;
  ref.left.yaw = left.theta;
  ref.right.position = right.position;
  ref.right.yaw = right.theta;
  ref.torsoYaw = yaw;

  StandingResult result;
  Eigen::VectorXd next(model.nq());
  for (int iter = 0; iter < 400; ++iter) {
    // Gains 1 with a step of 0.5 s: each iteration removes half of every task error.
    const Eigen::VectorXd& v = ik.solve(model, q, q.tail(model.jointCount()), ref, 0.5);
    model.integrate(q, v, 0.5, next);
    q = next;
    const control::IkErrors& e = ik.errors();
    result.comError = e.com.norm();
    result.footError = std::max(e.leftFoot.norm(), e.rightFoot.norm());
    if (result.comError < 1e-6 && result.footError < 1e-6 && e.torso.norm() < 1e-6) break;
  }
  ik.solve(model, q, q.tail(model.jointCount()), ref, 0.5);
  result.comError = ik.errors().com.norm();
  result.footError = std::max(ik.errors().leftFoot.norm(), ik.errors().rightFoot.norm());
  result.converged = result.comError < 1e-4 && result.footError < 1e-4;
  result.q = q;
  return result;
}

}  // namespace wos::sim
