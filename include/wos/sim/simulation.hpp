#pragma once
/// @file simulation.hpp
/// The simulated world: a scenario's scene with the HRP-4-like robot in MuJoCo, its layout
/// (which joint, site and geom is which), joint-level PD servos with gravity compensation, and the
/// contact analysis that tells a fall (a contact between the world and anything but a foot) and
/// the friction ratio of assumption A4.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "wos/control/kinematic_model.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/scene.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::sim {

/// Indices of the robot's parts in a compiled model.
struct RobotLayout {
  /// Finds every part by name in `m`; throws std::runtime_error if one is missing.
  explicit RobotLayout(const mjModel* m);

  int rootBody = -1;               ///< the floating base "body"
  int jointCount = 0;              ///< hinge joints after the free joint (24)
  std::vector<int> actuatorJoint;  ///< for each actuator, the joint index 0..jointCount-1 it drives
  std::vector<std::string> jointNames;                ///< joint i's name
  std::array<int, control::kFrameCount> frameSite{};  ///< site of each control::Frame
  std::array<int, 2> footGeom{};  ///< geoms of the left (0) and right (1) foot boxes
  int firstRobotBody = 1;         ///< bodies >= this belong to the robot
};

/// Per-joint PD gains of the servos. The damping is realised as the joints' viscous damping,
/// which MuJoCo's Euler integrator treats implicitly (stable for any value, even on light links),
/// plus a feed-forward kd * qd_command.
struct ServoGains {
  Eigen::VectorXd kp;  ///< stiffness [N m/rad] (jointCount)
  Eigen::VectorXd kd;  ///< damping [N m s/rad] (jointCount)
  /// Gains suited to the HRP-4-like robot: stiff legs and waist, softer arms and neck.
  static ServoGains defaults(const RobotLayout& layout);
};

/// Contact forces seen at one instant.
struct ContactReport {
  std::array<Vec3, 2> footForce{
      Vec3::Zero(), Vec3::Zero()};  ///< ground reaction on left/right foot, world frame [N]
  /// Moment of the ground reaction on left/right foot about its sole centre (site
  /// l_sole_center / r_sole_center), world frame [N m].
  std::array<Vec3, 2> footMoment{Vec3::Zero(), Vec3::Zero()};
  /// Assumption A4's ratio, measured: |sum of the tangential forces| / sum of the normal forces
  /// (each contact's own frame) over the support contacts of both feet (the contacts on faces
  /// within SimulationOptions::supportNormalMinZ of horizontal), if that normal force carries at
  /// least SimulationOptions::minSupportFraction of the robot's weight (else 0: an instant of
  /// impact recoil, no support). A riser pushing a foot is a strike, not friction: riserForce.
  double frictionRatio = 0.0;
  /// The same ratio foot by foot, the largest over the feet whose support normal force is at
  /// least SimulationOptions::minFootLoadFraction of the weight (0 if none).
  double footFrictionRatio = 0.0;
  /// Magnitude of the total force of the foot contacts that are not support contacts: a sole's
  /// edge or toe striking or leaning on a riser or an edge [N].
  double riserForce = 0.0;
  bool nonFootContact = false;  ///< any contact between the world and a non-foot robot geom
  int footContacts = 0;         ///< number of foot contact points
};

/// Options of the simulation.
struct SimulationOptions {
  double timestep = 0.002;           ///< physics step [s] (2 ms or less)
  SceneOptions scene;                ///< world generation
  double minSupportFraction = 0.5;   ///< see ContactReport::frictionRatio
  double minFootLoadFraction = 0.2;  ///< see ContactReport::footFrictionRatio
  /// A foot contact is a support contact if the z of its normal is at least this (cos 25.8 deg);
  /// see ContactReport::frictionRatio [-].
  double supportNormalMinZ = 0.9;
};

/// A scenario's world with the robot, stepped by MuJoCo.
class Simulation {
 public:
  /// Builds the scene of `scenario` around `robotXml` (MJCF text) and compiles it.
  Simulation(const Scenario& scenario, const std::string& robotXml,
             const SimulationOptions& options = {});

  /// The compiled model.
  const mjModel* model() const { return model_.get(); }
  /// The state.
  mjData* data() { return data_.get(); }
  /// The state (read-only).
  const mjData* data() const { return data_.get(); }
  /// Parts of the robot.
  const RobotLayout& layout() const { return layout_; }
  /// Simulated time [s].
  double time() const { return data_->time; }
  /// The scene's MJCF text (for debugging and the run directory).
  const std::string& xml() const { return xml_; }

  /// Sets q (nq) and v (nv), zeroes controls, recomputes everything derived (mj_forward).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Copies the current q and v.
  void getState(Eigen::VectorXd& q, Eigen::VectorXd& v) const;
  /// Installs the servo gains (sets the joints' damping to kd).
  void setServoGains(const ServoGains& gains);
  /// The servo gains in use.
  const ServoGains& servoGains() const { return gains_; }
  /// Applies PD torques towards (qCommand, qdCommand) (jointCount each) plus gravity and bias
  /// compensation (qfrc_bias), the total clamped to the motors' torque limits (the damping
  /// included), then one physics step.
  void stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand);
  /// The same with a feed-forward torque (jointCount) in place of qfrc_bias.
  void stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand,
                 const Eigen::VectorXd& tauFeedforward);
  /// The contacts of the current state.
  ContactReport contacts() const;
  /// Position of the whole robot's centre of mass [m] (valid after a step or setState).
  Vec3 com() const;
  /// Height of the floating base origin [m].
  double baseHeight() const { return data_->qpos[2]; }
  /// The motors' torque limits (jointCount) [N m].
  const Eigen::VectorXd& torqueLimits() const { return torqueLimit_; }
  /// The servo torques of the last step, after clamping (jointCount) [N m].
  const Eigen::VectorXd& motorTorques() const { return motorTorque_; }
  /// Joint-steps whose servo torque had to be clamped to the limit, since construction.
  long torqueSaturations() const { return saturations_; }
  /// Moves the scenario's moving obstacles (mocap bodies) to where they are at time t [s], as
  /// buildElevationMap(scenario, t) has them (far below the world while absent), and updates
  /// their bodies' and geoms' world poses at once (a DepthSensor::capture sees them before the
  /// next step). Allocation-free.
  void updateMovingObstacles(double t);
  /// Number of the scenario's moving obstacles (mocap bodies "moving_obstacle_<i>").
  int movingObstacleCount() const { return static_cast<int>(movingObstacles_.size()); }

 private:
  void servoStep(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand,
                 const Eigen::VectorXd* tauFeedforward);

  std::string xml_;
  ModelPtr model_;
  DataPtr data_;
  RobotLayout layout_;
  SimulationOptions options_;
  ServoGains gains_;
  double weight_ = 0.0;          // m g [N]
  Eigen::VectorXd torqueLimit_;  // per joint [N m]
  Eigen::VectorXd motorTorque_;  // per joint, last step [N m]
  long saturations_ = 0;
  // The scenario's moving obstacles, in mocap body order, names cleared (so that
  // MovingObstacle::at copies no heap string in the control loop).
  std::vector<MovingObstacle> movingObstacles_;
  std::vector<int> obstacleBody_;           // body id of each moving obstacle
  std::vector<double> obstacleHalfHeight_;  // half height of each obstacle's box [m]
  double hiddenZ_ = 0.0;                    // z of an absent obstacle's centre [m]
};

}  // namespace wos::sim
