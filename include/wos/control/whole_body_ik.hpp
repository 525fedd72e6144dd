#pragma once
/// @file whole_body_ik.hpp
/// The kinematic controller of the paper (Sec. 3.1): whole-body differential inverse kinematics
/// that maps the CoM reference p_c^r (from IS-MPC) and the swing-foot reference phi^r (sampled
/// from the plan) to a generalised velocity, hence joint commands q_dot^r.
///
/// Two priority levels, solved by damped least squares with null-space projection:
///   level 1 (15 rows): both feet (6 each; a foot in contact keeps zero velocity, the swing foot
///                      tracks its reference) and the CoM (3);
///   level 2 (6 + joints rows, weighted): upright waist with the stance's yaw (3), neck yaw and
///                      pitch setpoints (2, for gaze control), a nominal posture (every joint),
///                      and, if IkSettings::comHeightWeight > 0, the CoM height, and if
///                      IkSettings::swingTiltWeight > 0, the swing sole's roll and pitch (each
///                      moved out of level 1).
/// Each task is closed-loop: reference velocity + gain x error, with the error measured at the
/// configuration given to solve() (the state estimate while walking).
/// Joint limits: joints that would run into their range (minus a margin) faster than a velocity
/// damper allows (IkSettings::jointLimitGain) are held at the damper's rate, joints beyond their
/// own rate limit (setJointRateLimits) are held at it, and the problem is solved again for the
/// other joints (saturation in the null space); every rate is bounded by maxJointRate by
/// scaling the whole solution; finally, with IkSettings::jointAccelerationLimit, each joint rate
/// moves from the previous solve()'s by at most that limit times dt (the changes of active set
/// above, a lock or a scaling, are not passed to the servos as steps of velocity), inside the
/// damper's bounds, which win. All memory is allocated at construction; solve() allocates nothing.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "wos/control/kinematic_model.hpp"

namespace wos::control {

/// The reference of one foot for one control step.
struct FootReference {
  bool inContact = true;         ///< true: the foot is a support (zero velocity); false: it swings
  Vec3 position = Vec3::Zero();  ///< target of the sole centre [m]
  double yaw = 0.0;              ///< target yaw [rad] (roll and pitch are zero: flat foot)
  Vec3 velocity = Vec3::Zero();  ///< feed-forward velocity [m/s] (ignored in contact)
  double yawRate = 0.0;          ///< feed-forward yaw rate [rad/s] (ignored in contact)
  /// Roll and pitch of the target in the world, as a rotation vector applied after the yaw
  /// (x, y components; [rad]): zero for a flat foot, set by a tilt feedback of the swing sole.
  Vec2 tilt = Vec2::Zero();
};

/// Everything the controller tracks in one control step.
struct IkReference {
  Vec3 comPosition = Vec3::Zero();  ///< p_c^r [m]
  Vec3 comVelocity = Vec3::Zero();  ///< p_c_dot^r [m/s]
  FootReference left;               ///< left foot
  FootReference right;              ///< right foot
  double torsoYaw = 0.0;            ///< yaw of the upright waist [rad]
  double torsoYawRate = 0.0;        ///< [rad/s]
  double neckYaw = 0.0;             ///< neck pan setpoint [rad]
  double neckPitch = 0.0;           ///< neck tilt setpoint [rad]
};

/// Gains [1/s], weights and numerical settings of the controller.
struct IkSettings {
  double comGain = 10.0;        ///< CoM position error gain [1/s]
  double swingGain = 20.0;      ///< swing-foot pose error gain [1/s]
  double contactGain = 0.0;     ///< pose error gain of feet in contact [1/s] (0: velocity only)
  double torsoGain = 10.0;      ///< waist orientation error gain [1/s]
  double neckGain = 5.0;        ///< neck setpoint gain [1/s]
  double postureGain = 2.0;     ///< nominal posture gain [1/s]
  double torsoWeight = 1.0;     ///< level-2 weight of the waist orientation
  double neckWeight = 0.1;      ///< level-2 weight of the neck setpoints
  double postureWeight = 1e-3;  ///< level-2 weight of the nominal posture
  /// Level-2 weight of the CoM height; 0 keeps the CoM height in level 1. With a positive weight
  /// the feet take precedence over the CoM height: where a foot cannot reach its target with the
  /// CoM at its reference height (stepping down, long steps between heights), the CoM yields.
  double comHeightWeight = 0.0;
  /// Level-2 weight of the swing sole's roll and pitch; 0 keeps them in level 1. With a positive
  /// weight the swing sole may tilt where holding it flat would drive its ankle into a limit (a
  /// high swing close behind the support leg), instead of the hips, waist and arms being
  /// rearranged at speed to hold it flat.
  double swingTiltWeight = 0.0;
  double damping1 = 1e-8;          ///< damping of level 1 (added to J1 J1^T)
  double damping2 = 1e-6;          ///< damping of level 2 (added to the normal matrix)
  double jointLimitMargin = 0.01;  ///< distance kept from each joint limit [rad]
  /// Velocity damper of the joint limits: a joint moves toward its limit (minus the margin) at
  /// most at this gain times its distance to it, so that it slows down before it (0: a joint
  /// about to leave its range reaches the margin at the end of the step) [1/s].
  double jointLimitGain = 20.0;
  /// Joints (0-based, after the floating base) left out of the level-1 tasks (feet and CoM): they
  /// follow the level-2 tasks only (the walk puts the shoulder rolls here, so that the arms do not
  /// swing out to move the CoM).
  std::vector<int> postureOnlyJoints;
  /// The neck's yaw and pitch joints (0-based, after the floating base) that the neck setpoints
  /// drive; -1: the joint named NECK_Y / NECK_P in the model, if any (the hrp4like naming);
  /// -2: none.
  int neckYawJoint = -1;
  int neckPitchJoint = -1;     ///< see neckYawJoint
  double maxJointRate = 10.0;  ///< bound on every joint rate [rad/s]
  /// Bound on each joint rate's change from one solve() to the next, over its dt [rad/s^2] (0:
  /// none). The first solve() starts from rest (resetRates()).
  double jointAccelerationLimit = 0.0;
  int maxLockIterations = 6;  ///< re-solves allowed for joint-limit locking
};

/// Task-space errors measured in the last solve().
struct IkErrors {
  Vec3 com = Vec3::Zero();        ///< p_c^r - p_c [m]
  Vec3 leftFoot = Vec3::Zero();   ///< left sole position error [m]
  Vec3 rightFoot = Vec3::Zero();  ///< right sole position error [m]
  Vec3 torso = Vec3::Zero();      ///< waist orientation error (rotation vector, world) [rad]
  int lockedJoints = 0;           ///< joints locked at a limit
  int rateSaturatedJoints = 0;    ///< joints held at their own rate limit
};

/// Whole-body differential inverse kinematics (see the file comment).
class WholeBodyIk {
 public:
  /// Sizes everything for `model`; `nominalPosture` (jointCount) is the level-2 posture target.
  /// The neck joints are found by name ("NECK_Y", "NECK_P"); missing ones disable that task.
  WholeBodyIk(const KinematicModel& model, const Eigen::VectorXd& nominalPosture,
              IkSettings settings = {});

  /// Computes the generalised velocity v (nv) that tracks `ref` from configuration `q` (sets
  /// `model` to q). `jointCommand` (jointCount) is the current joint command, checked against
  /// the joint limits after integration over `dt` [s].
  const Eigen::VectorXd& solve(KinematicModel& model, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& jointCommand, const IkReference& ref,
                               double dt);

  /// The errors measured in the last solve().
  const IkErrors& errors() const { return errors_; }
  /// The settings.
  const IkSettings& settings() const { return settings_; }
  /// Replaces the settings (gains may change between phases); throws std::invalid_argument on a
  /// negative or non-finite jointAccelerationLimit, as the constructor does.
  void setSettings(const IkSettings& s);
  /// Per-joint rate limits (jointCount; +inf: none) [rad/s]: a joint beyond its limit is held at
  /// it while the others are re-solved. Empty: none (maxJointRate only).
  void setJointRateLimits(const Eigen::VectorXd& limits) { rateLimits_ = limits; }
  /// The joint rates the acceleration bound starts from at the next solve() (jointCount, or
  /// empty: rest) [rad/s].
  void resetRates(const Eigen::VectorXd& rates = Eigen::VectorXd());

 private:
  void buildTasks(KinematicModel& model, const Eigen::VectorXd& q, const IkReference& ref);
  void solveLevels();
  // The rates [lo, hi] joint i may have this step: within its range minus the margin, through
  // the velocity damper (IkSettings::jointLimitGain) [rad/s].
  void limitRates(const KinematicModel& model, const Eigen::VectorXd& jointCommand, int i,
                  double dt, double& lo, double& hi) const;

  IkSettings settings_;
  int nv_, nj_, neckYaw_, neckPitch_;
  Eigen::VectorXd nominal_;
  Eigen::MatrixXd jacobian6_;                  // 6 x nv scratch
  Eigen::MatrixXd j1_, j1Free_, j2_, j2Free_;  // level Jacobians (15 x nv, (8 + nj) x nv)
  Eigen::VectorXd r1_, r2_, w2_;               // level targets and level-2 weights
  Eigen::VectorXd r1w_, r2w_;  // the targets less the fixed-rate joints' contribution
  Eigen::VectorXd fixed_;      // rates of the joints held at their rate limit (nv)
  bool anyFixed_ = false;
  Eigen::MatrixXd g1_, y1_, n1_, a2_, a2w_, h2_;  // J1 J1^T, G^-1 J1, N1, J2 N1, W J2 N1, normal
  Eigen::VectorXd v1_, b2_, z_, v_;
  Eigen::LLT<Eigen::MatrixXd> llt1_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt2_;
  std::vector<char> locked_;
  Eigen::VectorXd rateLimits_;  // per joint [rad/s] (empty: none)
  Eigen::VectorXd lastRates_;   // joint rates of the previous solve() (jointCount) [rad/s]
  IkErrors errors_;
};

/// The rotation vector (axis x angle) of a rotation matrix, the log map of SO(3) [rad].
Vec3 rotationVector(const Eigen::Matrix3d& r);
/// The rotation about z by yaw [rad].
Eigen::Matrix3d rotationZ(double yaw);

}  // namespace wos::control
