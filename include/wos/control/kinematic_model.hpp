#pragma once
/// @file kinematic_model.hpp
/// The kinematic model the whole-body controller works against (paper Sec. 3.1, "kinematic
/// controller"): a floating-base humanoid with generalised coordinates q (nq: base position [m],
/// base orientation quaternion (w, x, y, z), then one angle per joint [rad]) and generalised
/// velocity v (nv = 6 + joints: base linear velocity in the world frame [m/s], base angular
/// velocity in the base frame [rad/s], then joint rates [rad/s]). This is MuJoCo's free-joint
/// convention; the MuJoCo implementation lives in the sim module.

#include <Eigen/Core>
#include <string_view>

#include "wos/core/types.hpp"

namespace wos::control {

/// A rigid-body pose in the world frame.
struct Pose {
  Vec3 position = Vec3::Zero();                            ///< origin [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< columns: the frame's axes in world
};

/// The frames the controller's tasks refer to.
enum class Frame {
  LeftSole,   ///< centre of the left sole (the footstep representative point), axes of the foot
  RightSole,  ///< centre of the right sole
  Pelvis,     ///< the waist (floating base)
  Torso,      ///< the chest, above the waist joints
  Head,       ///< the head camera frame
};

/// Number of frames in Frame.
inline constexpr int kFrameCount = 5;

/// The sole frame of a foot.
constexpr Frame soleFrame(Foot f) {
  return f == Foot::Left ? Frame::LeftSole : Frame::RightSole;
}

/// Abstract forward kinematics of a floating-base humanoid: set a configuration, then query frame
/// poses, the centre of mass and their Jacobians (with respect to v). Not thread-safe.
class KinematicModel {
 public:
  virtual ~KinematicModel() = default;

  /// Size of q (7 + joints).
  virtual int nq() const = 0;
  /// Size of v (6 + joints).
  virtual int nv() const = 0;
  /// Number of actuated joints (nv - 6); joint i has q index 7 + i and v index 6 + i.
  int jointCount() const { return nv() - 6; }
  /// Index of the named joint in 0..jointCount()-1, or -1 if there is none.
  virtual int jointIndex(std::string_view name) const = 0;
  /// Lower limit of joint i [rad].
  virtual double jointLower(int i) const = 0;
  /// Upper limit of joint i [rad].
  virtual double jointUpper(int i) const = 0;
  /// Total mass [kg].
  virtual double totalMass() const = 0;

  /// Sets the configuration q (nq) and updates every kinematic quantity below.
  virtual void setConfiguration(const Eigen::VectorXd& q) = 0;
  /// Centre of mass p_c at the current configuration [m].
  virtual Vec3 com() const = 0;
  /// CoM Jacobian (3 x nv): p_c_dot = J v.
  virtual void comJacobian(Eigen::Ref<Eigen::MatrixXd> j) const = 0;
  /// Pose of a frame at the current configuration.
  virtual Pose framePose(Frame f) const = 0;
  /// Frame Jacobian (6 x nv): rows 0-2 the linear velocity of the frame origin, rows 3-5 the
  /// angular velocity, both in the world frame.
  virtual void frameJacobian(Frame f, Eigen::Ref<Eigen::MatrixXd> j) const = 0;
  /// qOut = q (+) v dt: integrates a generalised velocity over dt [s] (quaternion-aware).
  virtual void integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt,
                         Eigen::VectorXd& qOut) const = 0;
};

}  // namespace wos::control
