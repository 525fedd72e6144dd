#pragma once
/// @file simulation.hpp
/// The simulated world: a scenario's scene with the HRP-4-like robot in MuJoCo, its layout
/// (which joint, site and geom is which), joint-level PD servos with gravity compensation, and the
/// contact analysis that tells a fall (a contact between the world and anything but a foot) and
/// the friction ratio of assumption A4.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "wos/control/kinematic_model.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/robot_model.hpp"
#include "wos/sim/scene.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::sim {

/// Indices of the robot's parts in a compiled model, found by the names its profile gives.
struct RobotLayout {
  /// Finds every part `profile` names in `m`. A missing part: an InputError naming the profile's
  /// file and field (std::runtime_error for a bare model, which follows the hrp4like naming).
  RobotLayout(const mjModel* m, const RobotProfile& profile);

  int rootBody = -1;               ///< the floating base's body (RobotProfile::baseBody)
  int jointCount = 0;              ///< hinge joints after the free joint (24)
  std::vector<int> actuatorJoint;  ///< for each actuator, the joint index 0..jointCount-1 it drives
  std::vector<std::string> jointNames;  ///< joint i's name
  std::vector<signed char> legJoint;    ///< joint i is one of the legs' roles (hip, knee, ankle)
  std::vector<signed char> waistJoint;  ///< joint i is a waist joint
  std::array<int, control::kFrameCount> frameSite{};  ///< site of each control::Frame
  std::array<std::vector<int>, 2>
      footGeoms;                      ///< collision geoms of the left (0) and right (1) foot
  std::vector<signed char> geomFoot;  ///< per geom of the model: 0 left foot, 1 right, -1 neither
  /// Each sole's rectangle (length along its site's x, width along y) [m]: the profile's size, or
  /// the largest rectangle centred on the sole site inside the foot geoms' bounding box (at the
  /// model's reference pose, rounded to 0.1 mm).
  std::array<FootGeometry, 2> sole;
  /// The sole both feet are planned and controlled with: the smaller length and width of the two.
  FootGeometry commonSole() const {
    return {std::min(sole[0].length, sole[1].length), std::min(sole[0].width, sole[1].width)};
  }
  int firstRobotBody = 1;  ///< bodies >= this belong to the robot
};

/// Per-joint PD gains of the servos. The damping is realised as the joints' viscous damping,
/// which MuJoCo's Euler integrator treats implicitly (stable for any value, even on light links),
/// plus a feed-forward kd * qd_command.
struct ServoGains {
  Eigen::VectorXd kp;  ///< stiffness [N m/rad] (jointCount)
  Eigen::VectorXd kd;  ///< damping [N m s/rad] (jointCount)
  /// Gains suited to the HRP-4-like robot: stiff legs and waist (RobotLayout::legJoint,
  /// waistJoint), softer arms and neck.
  static ServoGains defaults(const RobotLayout& layout);
  /// The gains `set` gives each joint by its class (RobotLayout::legJoint, waistJoint).
  static ServoGains of(const RobotLayout& layout, const ServoGainSet& set);
  /// Gains derived from the robot by dynamic similarity with hrp4like (docs/robot.md, "Servo
  /// gains"): hrp4like's gains (ServoGainSet{}) with stiffness scaled by m h / (m0 h0) (the
  /// inverted pendulum's gravity stiffness m g h) and damping by that times sqrt(h / h0) (time
  /// scales as sqrt(h / g)), for a robot of mass `mass` [kg] whose CoM stands `comHeight` [m]
  /// above its soles at its nominal posture; m0, h0: hrp4like's (kHrp4likeMass,
  /// kHrp4likeComHeight). Keeps each joint's natural frequency x sqrt(h / g) and damping ratio.
  static ServoGains derived(const RobotLayout& layout, double mass, double comHeight);
  /// hrp4like's total mass [kg] (data/robots/hrp4like.xml, as compiled).
  static constexpr double kHrp4likeMass = 38.054878999999993;
  /// hrp4like's CoM height above its soles at its nominal posture (hrp4like.yaml) [m].
  static constexpr double kHrp4likeComHeight = 0.77070990677374451;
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
  /// Normal force of each foot's support contacts (left, right) [N].
  std::array<double, 2> supportNormal{0.0, 0.0};
  /// True if frictionRatio was measured (the support contacts carry enough of the weight).
  bool frictionMeasured = false;
  bool nonFootContact = false;  ///< any contact between the world and a non-foot robot geom
  int nonFootGeom = -1;         ///< the first such robot geom (Simulation::geomName) (-1: none)
  int footContacts = 0;         ///< number of foot contact points
};

/// The contact model of the feet with the world (docs/simulation.md, "Contacts"). The foot geoms
/// get MuJoCo priority 1, so that these parameters are the ones MuJoCo uses for every foot-world
/// contact (with equal priorities it would mix them with the world's defaults).
struct ContactSettings {
  double friction = 0.7;             ///< Coulomb friction coefficient mu of foot-world contacts [-]
  double torsionalFriction = 0.005;  ///< torsional friction [m]
  double rollingFriction = 0.0001;   ///< rolling friction [m]
  /// solref (time constant [s], damping ratio [-]) of the foot contacts.
  std::array<double, 2> solref{0.01, 1.0};
  /// solimp (d0, d_width, width [m]) of the foot contacts.
  std::array<double, 3> solimp{0.9, 0.95, 0.001};
  /// Friction of every other robot-world contact (shins, hands when falling) [-]; <= 0: mu.
  double otherFriction = 0.0;
  /// MuJoCo's impratio, the ratio of the frictional to the normal constraints' impedance with
  /// elliptic cones, set on the model whatever its file says [-] (>= 1). 10 makes static friction
  /// stick: with 1, MuJoCo's soft friction let a loaded sole creep at friction ratios near 0.1
  /// (docs/simulation.md, "Contacts").
  double impratio = 10.0;
};

/// Options of the simulation.
struct SimulationOptions {
  double timestep = 0.002;  ///< physics step [s] (2 ms or less)
  SceneOptions scene;       ///< world generation
  ContactSettings contact;  ///< the feet's contact model
  /// The motors' speed envelope: the torque a motor can apply in the direction of its joint's
  /// motion falls linearly from the torque limit at (1 - speedDerating) x the speed limit to
  /// zero at the speed limit (beyond it a motor can only brake; it brakes only as the servo law
  /// asks) [-]; < 0: no speed envelope. (A back-EMF-like forced braking beyond the limit was
  /// measured: 20 instead of 23 of the 25 stored walks reached the goal.)
  double speedDerating = 0.1;
  /// Scale of every joint's armature (rotor inertia x gear ratio^2) from the robot model [-].
  double armatureScale = 1.0;
  /// Model error of the simulated robot (the controller's model, controllerModel(), stays
  /// nominal): 0 none; else the seed of a perturbation of every robot link's mass (and inertia)
  /// by a factor uniform in [1 - massError, 1 + massError] and of its centre of mass by a
  /// uniformly random offset of length up to comError.
  unsigned modelErrorSeed = 0;
  double massError = 0.1;            ///< relative link mass error [-]
  double comError = 0.01;            ///< link centre-of-mass offset bound [m]
  double minSupportFraction = 0.5;   ///< see ContactReport::frictionRatio
  double minFootLoadFraction = 0.2;  ///< see ContactReport::footFrictionRatio
  /// A foot contact is a support contact if the z of its normal is at least this (cos 25.8 deg);
  /// see ContactReport::frictionRatio [-].
  double supportNormalMinZ = 0.9;
  /// Model variant of the simulated robot only ("heavy soles"; the controller's model,
  /// controllerModel(), stays nominal): each foot link (the body of each foot geom) gets a mass of
  /// 1 kg and an inertia of diag(1, 1, 1) kg m^2 about its centre of mass, and no joint has any
  /// armature (applied after armatureScale and the model error).
  bool heavySoles = false;
};

/// A scenario's world with the robot, stepped by MuJoCo.
class Simulation {
 public:
  /// Builds the scene of `scenario` around `robot` (its MJCF text) and compiles it.
  Simulation(const Scenario& scenario, const Robot& robot, const SimulationOptions& options = {});

  /// The compiled model of the simulated world.
  const mjModel* model() const { return model_.get(); }
  /// The model the controller knows: the world as compiled, before any model error (equal to
  /// model() up to SimulationOptions::modelErrorSeed's perturbation).
  const mjModel* controllerModel() const { return nominal_ ? nominal_.get() : model_.get(); }
  /// The state.
  mjData* data() { return data_.get(); }
  /// The state (read-only).
  const mjData* data() const { return data_.get(); }
  /// Parts of the robot.
  const RobotLayout& layout() const { return layout_; }
  /// The robot's profile (names of its parts and roles).
  const RobotProfile& profile() const { return profile_; }
  /// Simulated time [s].
  double time() const;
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
  /// compensation (qfrc_bias), then one physics step. The torque each motor applies, its damping
  /// part included, stays within the motor's limit and its speed envelope: an unsaturated joint's
  /// damping is integrated implicitly (MuJoCo's dof_damping, stable on light links), a saturated
  /// joint gets exactly its limit torque with no damping, and a step whose implicitly damped
  /// torque comes out beyond a limit is re-integrated with that joint saturated.
  void stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand);
  /// The same with a feed-forward torque (jointCount) in place of qfrc_bias.
  void stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand,
                 const Eigen::VectorXd& tauFeedforward);
  /// The contacts of the current state.
  ContactReport contacts() const;
  /// Position of the whole robot's centre of mass [m] (valid after a step or setState).
  Vec3 com() const;
  /// Height of the floating base origin [m].
  double baseHeight() const;
  /// The motors' torque limits (jointCount) [N m].
  const Eigen::VectorXd& torqueLimits() const { return torqueLimit_; }
  /// The joints' speed limits (jointCount; +inf where the model gives none) [rad/s].
  const Eigen::VectorXd& speedLimits() const { return speedLimit_; }
  /// The torques the motors actually applied over the last step, servo and damping together
  /// (jointCount) [N m]: within the limits (see stepServo).
  const Eigen::VectorXd& motorTorques() const { return motorTorque_; }
  /// The joint speeds at the end of the last step (jointCount) [rad/s].
  const Eigen::VectorXd& jointSpeeds() const { return jointSpeed_; }
  /// Joint-steps whose servo torque had to be clamped to the limit, since construction.
  long torqueSaturations() const { return saturations_; }
  /// Steps that had to be re-integrated because an implicitly damped joint's applied torque
  /// came out beyond its limit, since construction.
  long torqueRedos() const { return redos_; }
  /// The contact model in use (friction from the scenario or the options).
  const ContactSettings& contactSettings() const { return options_.contact; }
  /// The robot's weight m g [N].
  double weight() const { return weight_; }
  /// The robot's CoM height above the mean of its sole sites at its nominal posture (the
  /// model's reference pose with the profile's nominal_posture) [m].
  double nominalComHeight() const;
  /// The robot's size as a multiple of hrp4like's: nominalComHeight() / kHrp4likeComHeight
  /// (exactly 1 within 1e-9), by which the walk scales its planner and gait defaults
  /// (docs/robot.md, "Planner and gait for another robot").
  double lengthScale() const { return lengthScale_; }
  /// The robot's total mass [kg].
  double mass() const;
  /// Plausibility checks of the robot model, one sentence per finding, naming the link or joint
  /// (docs/robot.md, "Sanity checks"): a link whose principal inertia exceeds twice what its
  /// mass allows within the reach of its geoms, no collision geometry but the feet, a joint with
  /// no armature whose servo on the lightest load (its distal links) is faster than the physics
  /// step can integrate. Empty for the bundled robot.
  std::vector<std::string> sanityWarnings() const;
  /// The inertia about joint j's axis (0-based, after the floating base) of the links it moves
  /// when the links on its other side are held: `distal` its subtree (a swinging limb), else the
  /// rest of the robot (a leg joint in stance) [kg m^2], at the present state, without armature.
  double jointLoadInertia(int j, bool distal) const;
  /// Position of a control frame's site [m].
  Vec3 framePosition(control::Frame f) const;
  /// Rotation of a control frame's site (columns: its axes in world).
  Eigen::Matrix3d frameRotation(control::Frame f) const;
  /// Position of the floating base (waist) origin [m].
  Vec3 basePosition() const;
  /// Size of the configuration q.
  int nq() const;
  /// Size of the velocity v.
  int nv() const;
  /// Number of geoms in the world (robot and scene).
  int geomCount() const;
  /// The name of geom i, else that of its body, else "geom i".
  std::string geomName(int i) const;
  /// The model's reference configuration (MuJoCo's qpos0, nq).
  Eigen::VectorXd referenceConfiguration() const;
  /// The range [rad] of the joint `name` shrunk by `margin` on both sides; false (and nothing
  /// written) if there is no such joint, it is unlimited or the shrunk range is empty.
  bool jointRange(const std::string& name, double margin, double& lower, double& upper) const;
  /// Applies an external force [N] at the floating base's CoM (and a torque [N m]), world frame,
  /// until changed (a push; zero to stop).
  void setBaseWrench(const Vec3& force, const Vec3& torque = Vec3::Zero());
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
  void applyContactSettings(const ContactSettings& c);
  void applyModelError(const SimulationOptions& o);
  void applyHeavySoles();
  // Copies the model as compiled into nominal_ (the controller's) before the first change of
  // the simulated one; nothing if it is already kept.
  void keepNominalModel();

  std::string xml_;
  RobotProfile profile_;
  ModelPtr model_;
  ModelPtr nominal_;  // the unperturbed model, if a model error was applied
  DataPtr data_;
  RobotLayout layout_;
  SimulationOptions options_;
  ServoGains gains_;
  double weight_ = 0.0;          // m g [N]
  double lengthScale_ = 1.0;     // see lengthScale()
  Eigen::VectorXd torqueLimit_;  // per joint [N m]
  Eigen::VectorXd speedLimit_;   // per joint [rad/s]
  Eigen::VectorXd motorTorque_;  // per joint, last step [N m]
  Eigen::VectorXd jointSpeed_;   // per joint, end of the last step [rad/s]
  // Servo scratch (jointCount): the torque of each joint's PD law, whether it is saturated this
  // step, and the state before mj_step2 for a re-integration.
  Eigen::VectorXd ctrlTorque_;
  Eigen::VectorXd massDiagonal_;       ///< the joints' mass-matrix diagonal before the damping
  std::vector<signed char> released_;  ///< per joint: released from saturation in this step
  std::vector<signed char>
      saturated_;  ///< per joint: -1 at the lower torque bound, +1 the upper, 0 free
  Eigen::VectorXd savedQpos_, savedQvel_, savedWarmstart_;
  long saturations_ = 0;
  long redos_ = 0;
  // The scenario's moving obstacles, in mocap body order, names cleared (so that
  // MovingObstacle::at copies no heap string in the control loop).
  std::vector<MovingObstacle> movingObstacles_;
  std::vector<int> obstacleBody_;           // body id of each moving obstacle
  std::vector<double> obstacleHalfHeight_;  // half height of each obstacle's box [m]
  double hiddenZ_ = 0.0;                    // z of an absent obstacle's centre [m]
};

/// Checks a robot before any walk, as wos will use it: MuJoCo compiles its model alone (its
/// errors then give the line numbers of the user's own file), then in a flat scene, where its
/// layout is read (the parts its profile names, the actuators' limits, speed limits). Throws
/// InputError naming `path` (the model or profile file) and the problem.
/// Returns Simulation::sanityWarnings() of the robot in the flat scene; with `found`, writes its
/// sole and length scale there (Robot::sole, Robot::lengthScale).
std::vector<std::string> checkRobotModel(const Robot& robot, const std::string& path,
                                         Robot* found = nullptr);

/// The robot every command walks, from `path` (empty: defaultRobotPath()): a robot profile
/// (.yaml, readRobotProfile) and the model it names, or a bare MJCF, which must follow the
/// hrp4like naming. The model is made self-contained by loadRobotModel (robot_model.hpp) and
/// checked by checkRobotModel before any planning or walking (its warnings in Robot::warnings).
/// Throws InputError naming the file.
Robot readRobot(const std::string& path);

}  // namespace wos::sim
