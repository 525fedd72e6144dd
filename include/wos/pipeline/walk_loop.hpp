#pragma once
/// @file walk_loop.hpp
/// The closed loop of the off-line case (paper Fig. 2, Sec. 3.1): IS-MPC gait generation every
/// delta = 10 ms, the whole-body kinematic controller every control step (2 ms), the simulated
/// robot's joint servos and physics every physics step (2 ms or less), feedback through the state
/// estimator. Deterministic (same inputs, same trajectory) and allocation-free after construction.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wos/control/contact_detector.hpp"
#include "wos/control/floating_base_estimator.hpp"
#include "wos/control/foot_damping.hpp"
#include "wos/control/stabilizer.hpp"
#include "wos/control/whole_body_ik.hpp"
#include "wos/core/footstep_plan.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/gait/step_adjustment.hpp"
#include "wos/pipeline/step_schedule.hpp"
#include "wos/pipeline/swing_margin.hpp"
#include "wos/pipeline/walk_quality.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/sim/centroidal_momentum.hpp"
#include "wos/sim/gravity_compensation.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/robot_sensors.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/sim/simulator_state_estimator.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::pipeline {

/// A scripted push: a constant force on the waist (at its centre of mass) for a while.
struct Push {
  double start = 0.0;         ///< when it begins [s]
  Vec3 force = Vec3::Zero();  ///< world frame [N]
  double duration = 0.1;      ///< [s]
  /// Its impulse [N s].
  double impulse() const { return force.norm() * duration; }
};

/// Timing and safety settings of the loop.
struct WalkLoopOptions {
  double physicsStep = 0.002;      ///< MuJoCo step [s]
  int physicsStepsPerControl = 1;  ///< physics steps per control (IK) step
  int controlStepsPerMpc = 5;      ///< control steps per MPC step (delta / control step)
  double minBaseHeight = 0.45;     ///< a fall: waist lower than this above the lower sole [m]
  double extraTime = 0.0;          ///< simulate this long after the gait generator finishes [s]
  double dcmFeedbackGain =
      1.0;                 ///< CoM target shift per metre of measured DCM error (0: open loop)
  bool safeApexes = true;  ///< re-deform each swing to clear the map by the margins below
  SwingMarginOptions swingMargins;  ///< margins of the swing re-deformation (swing_margin.hpp)
  /// Every step is executed with a smooth clearance-hugging height profile
  /// (pipeline::smoothClearanceProfile: minimum jerk, bounded speed, acceleration and jerk, a
  /// slow touch-down), its single support lengthened in steps of 10 % up to maxSingleSupport
  /// where the limits admit none in the plan's T_ss; false: the trajectory's own apex shape.
  bool smoothSwing = true;
  SwingProfileLimits swingLimits;  ///< the bounds of those profiles
  double maxSingleSupport = 2.5;   ///< longest T_ss the retiming may give a step [s]
  /// The feet's contact model; its friction applies where the scenario gives none.
  sim::ContactSettings contact;
  double frictionOverride = 0.0;  ///< > 0: this friction coefficient, whatever the scenario's [-]
  double armatureScale = 1.0;     ///< scale of the model's joint armatures [-]
  bool heavySoles = false;        ///< simulated robot only: sim::SimulationOptions::heavySoles
  /// Model error of the simulated robot only (sim::SimulationOptions::modelErrorSeed; 0: none).
  unsigned modelErrorSeed = 0;
  /// The controller's view of the robot. false: what a robot has, the simulated
  /// pelvis IMU, joint encoders and foot force/torque sensors (sim::RobotSensors, with noise and
  /// biases), each foot's contact from its measured force (control::ContactDetector) and the
  /// floating base from a kinematic-inertial filter (control::FloatingBaseEstimator): the CoM for
  /// the DCM feedback, the soles' poses for the touch-down re-anchoring, the swing-foot feedback
  /// and the stabiliser, the wrenches for the stabiliser. true: the simulator's exact state and
  /// contact forces (an option, for comparisons); false, the default: the sensors through the
  /// contact detector and the floating-base estimator (measured: docs/sensing.md, "In the loop").
  /// Fall detection and the strict figures always read the simulator.
  bool groundTruthState = false;
  /// Localization fixes per second of simulated time [1/s] (the paper's A3, Sec. 3.4: a
  /// localization module gives the head camera's world pose; here the simulator's, as
  /// perception::GroundTruthLocalization does on-line): each one measures the leg odometry's
  /// drift, which the next touch-down takes out of the estimate (relocalize()). 0: none (the
  /// controller walks the plan in its own drifting frame). The on-line walk sets 0 and gives the
  /// fixes of its own localization module instead.
  double localizationRate = 30.0;
  /// The most one touch-down moves the estimate by a localization fix [m]: the odometry's own
  /// drift is about 1 mm per step; a larger error (a sole that slid in a push recovery) is taken
  /// out over several steps, so that the estimate does not jump while the robot recovers.
  double maxRelocalizationStep = 0.002;
  /// The most one touch-down turns the estimate's yaw by a localization fix [rad]. The fix also
  /// measures the support sole's yaw error (the gyro's and the latched soles' yaw drift, which
  /// turns every later step's odometry: 0.029 rad after 50 s on the on-line Corridor, 2.5 cm
  /// off at its feet, before the yaw was fixed); the estimate turns about that sole.
  double maxRelocalizationYawStep = 0.002;
  sim::RobotSensorsOptions sensors;                      ///< the sensors' noise figures and seed
  control::FloatingBaseEstimatorSettings baseEstimator;  ///< the floating-base filter's gains
  /// The support switch follows the detected contact (control::ContactDetector on the foot
  /// wrenches: the sensors', or the simulator's with groundTruthState): a swing foot detected in
  /// contact near its landing (earlyTouchdownDistance) in the last earlyTouchdownWindow of its
  /// single support ends its step there (held where it landed); one not in contact at the planned
  /// touch-down is held at its landing pose for lateTouchdownGrace, then goes on down at
  /// swingLimits.touchdownSpeed until it is, the step ending at contact or after maxLateTouchdown.
  /// false: the clock alone: the default, because on the 25 stored walks the contact switch had 2
  /// falls against 1 (Ditch 2 fell; Ditch 3 reached its goal; docs/simulation.md). The gait
  /// generator keeps its timing either way.
  bool contactSwitch = false;
  /// Fraction of T_ss at its end in which a detected contact ends a step early [-]. 0 (off) by
  /// default: with 0.2, Ditch 2 fell after 3 early touch-downs (up to 40 ms early, within 2 cm of
  /// the planned footstep), the foot anchored where the swing had not finished its way.
  double earlyTouchdownWindow = 0.0;
  /// An early contact ends the step only with the sole this close to its planned landing [m]
  /// (farther, it is a tread edge or a riser met on the way: with none, Ditch 2 fell).
  double earlyTouchdownDistance = 0.02;
  /// Longest wait for a late touch-down [s] (at the 0.05 m/s touch-down speed, 0.25 s lowers the
  /// foot by 1.1 cm after the grace).
  double maxLateTouchdown = 0.25;
  /// A late foot is held at its landing pose this long before it goes on down [s]: the servos'
  /// lag (touch-downs measured 17-29 ms after T_ss on Rod 1 and Ditch 4).
  double lateTouchdownGrace = 0.03;
  /// Flat-foot attitude aid [1/s]: a foot carrying over a third of the weight with its CoP inside
  /// its sole stands flat on a horizontal patch (the world of stairs), so the tilt it has in the
  /// estimate is an error of the estimated base orientation, removed at this rate (0: the IMU's
  /// complementary filter alone; measured in docs/sensing.md).
  double flatFootTiltGain = 20.0;
  /// Leg odometry in double support: the lighter sole is re-latched at every control step where
  /// the kinematics put it relative to the more loaded one (its slide while its load builds up
  /// or fades does not move the estimate's world; docs/sensing.md).
  bool relatchLighterSole = true;
  /// The contact detector's thresholds (its `weight` and `sole` are set from the robot).
  control::ContactDetectorSettings contactDetection;
  std::vector<Push> pushes;  ///< scripted pushes (wos walk --push)
  /// Step adjustment (gait/step_adjustment.hpp): in single support, a DCM error of the robot
  /// against IS-MPC's beyond stepAdjustmentSettings.trigger moves the landing footstep to cancel
  /// it, within the legs' reach and on the landing's own patch (R1 with landingMargin), and
  /// closes IS-MPC's loop on the measured CoM (GaitGenerator::moveLanding, resetCom). On by
  /// default off-line; the on-line walk has no map of footholds for it yet (OnlineWalk).
  bool stepAdjustment = true;
  gait::StepAdjustmentSettings stepAdjustmentSettings;  ///< when and how far a landing moves
  double landingMargin = 0.02;  ///< a moved landing keeps its sole this far inside its patch [m]
  /// The swing foot reaches a moved landing this long before its touch-down [s].
  double landingShiftLead = 0.04;
  /// The kinematic controller's joint-rate bounds, as a fraction of each joint's speed limit [-]
  /// (a safety net: the retiming below keeps the plan's motion within retimeTarget).
  double jointRateFraction = 0.85;
  /// Joint-speed retiming: before walking, the motion is rolled out on the controller's model
  /// and every step whose joint rates exceed retimeTarget x the joints' speed limits gets a
  /// longer single support (at most x1.5 per round, up to maxSingleSupport), this many rounds
  /// (0: none).
  int retimeIterations = 3;
  double retimeTarget = 0.8;      ///< the fraction of the speed limits the retimed plan may use [-]
  WalkQualityThresholds quality;  ///< the strict definition of a good walk
  /// Swing-foot feedback: the controller's swing-foot target moves by this gain times the error
  /// of the measured swing sole to its reference (the servos' tracking error, which the model's
  /// own swing foot does not see) [-]; 0: feed-forward only. 2 since 2026-12-22 (was 1): the
  /// stabiliser's ankle offsets, which the model does not see, moved landings by a few mm more,
  /// onto risers and a torso onto a wall; 3 made the heavy-sole variant stamp
  /// (docs/benchmarks-history.md, "The stabiliser on by default").
  double swingFeedbackGain = 2.0;
  double swingFeedbackLimit = 0.05;  ///< bound on the norm of that target shift [m]
  /// Support-tilt compensation of the swing foot (in single support): when the estimated
  /// support sole is tilted against the controller model's (flat) one by more than
  /// supportTiltDeadband, the swing target turns by that tilt (this fraction of what exceeds the
  /// deadband) about the support sole, so that the real swing foot reaches the real ground, or
  /// a moved landing, while the support foot rolls on an edge (0: off) [-]. It never acts in
  /// the undisturbed stored walks (docs/simulation.md, "Step adjustment").
  double supportTiltCompensation = 1.0;
  double supportTiltDeadband = 0.01;  ///< support tilt left uncompensated [rad]
  /// Gain of the swing sole's tilt feedback: the measured roll and pitch of the swinging sole
  /// (the servos' tracking error, which the controller's model does not see) tilt the model's
  /// sole target the other way, so that the foot lands flat (0: off).
  double swingTiltFeedbackGain = 1.0;
  /// The arms stay close to the body: the shoulder rolls are left out of the CoM task
  /// (IkSettings::postureOnlyJoints), which otherwise swung them out by up to 0.33 rad and took an
  /// elbow into a wall's top on the on-line Corridor and dynamic Maze. The other arm joints still
  /// serve the CoM (with the whole arms left out, 20 instead of 24 of the 25 stored walks were
  /// good).
  bool armsHoldPosture = true;
  double swingTiltFeedbackLimit = 0.05;          ///< bound on that target tilt [rad]
  control::IkSettings ik = defaultIkSettings();  ///< kinematic controller gains
  /// Foot damping control of the ankles' roll and pitch (control/foot_damping.hpp): the CoP of
  /// each loaded foot is kept inside its sole (see copReferenceFromZmp). Off by default: in the
  /// measurements of docs/simulation.md it did not reduce the falls.
  bool footDamping = false;
  control::FootDampingSettings footDampingSettings;  ///< its gains
  /// The stabiliser on measured forces (control::Stabilizer, docs/stabilizer.md): its ankle
  /// admittance tracks each loaded sole's desired CoP (from the DCM feedback's desired ZMP, the
  /// wrench distributed over the feet), its foot force difference control adjusts the support
  /// soles' heights in double support. On by default since 2026-12-22, with swingFeedbackGain 2
  /// (measured: docs/benchmarks-history.md, "The stabiliser on by default"). It and foot damping
  /// act on the same ankle joints: the constructor refuses both at once. The CoM-shift DCM feedback
  /// (dcmFeedbackGain) stays.
  bool stabilizer = true;
  /// Its gains and switches: lipm_walking_controller's HRP-4 values but the ankle admittance,
  /// 0.002 rad/(N m s) instead of 0.01 (with 0.01 Rod seed 1 fell after 2 steps; measured,
  /// docs/benchmarks.md).
  control::StabilizerSettings stabilizerSettings = defaultStabilizerSettings();
  double copMargin = 0.02;  ///< the reference CoP keeps this far inside the sole's edges [m]
  /// Reference CoP: true, the point of the sole nearest the ZMP reference (Kajita-style CoP
  /// tracking); false, the measured CoP clamped into the shrunk sole (the ankle yields only near
  /// an edge).
  bool copReferenceFromZmp = false;
  /// Dynamics-consistent CoM reference (pipeline/zmp_compensation.hpp): the whole-body motion is
  /// rolled out on the controller's model before walking, its multi-body ZMP predicted, and the
  /// CoM reference shifted so that it falls back onto IS-MPC's ZMP (the swing leg's reaction).
  bool multibodyZmpCompensation = true;
  int compensationIterations = 2;  ///< roll-outs, each correcting the residual of the previous
  /// CoM height schedule: where the compensation's roll-out shows the CoM below its reference
  /// (the IK's level-2 height yields where a leg cannot reach, stepping down), the reference is
  /// lowered beforehand by a smooth lower envelope of that sag: its minimum over +-this window,
  /// averaged over +-this window (so never above the sag). 0: off, the CoM height yields only
  /// when the leg is stretched, and stops abruptly (Ditch: 1.87 x the weight) [s].
  double comHeightScheduleWindow = 0.25;
  /// Span of the roll-out after replacePlan() [s] (the shift fades to zero over its last second).
  double compensationHorizon = 5.0;

  /// The stabiliser's settings used while walking.
  static control::StabilizerSettings defaultStabilizerSettings() {
    control::StabilizerSettings s;
    s.ankleRollAdmittance = 0.002;
    s.anklePitchAdmittance = 0.002;
    return s;
  }

  /// The controller gains used while walking (feet in contact held at their footsteps).
  static control::IkSettings defaultIkSettings() {
    control::IkSettings s;
    s.contactGain = 10.0;
    s.comHeightWeight = 0.1;
    // A swing sole held flat in level 1 drove Ditch seed 3's swing ankle pitch into its limit
    // on a high step up close behind the support leg (traced); the IK then moved the waist and
    // arms at speed (a shoulder pitch at 1.03 x its speed limit), and the support foot took
    // 1.81 x the weight and slid 9 mm. In level 2 the sole tilts there instead (0.52 rad in
    // WholeBodyIk's test) and is held flat wherever it can be. Its weight is below the CoM
    // height's (0.1), so that the sole tilts before the CoM is lifted: with 1.0, three fresh Ditch
    // plans still had the CoM pushed up 5 cm under a 0.18 m swing apex (a shoulder pitch at
    // 1.13 x its speed limit, 1.87 x the weight); with 0.01 the four of them are good walks.
    s.swingTiltWeight = 0.01;
    // The IK's active-set changes (a joint locked by its limit damper or rate limit, the
    // solution scaled) stepped the servos' velocity feed-forward: 0.9 rad/s in 2 ms on a stance
    // knee, a 2.1 x weight spike on its foot (Ditch 4); 100 rad/s^2 bounds such steps to 0.2 rad/s.
    s.jointAccelerationLimit = 100.0;
    return s;
  }
};

/// One row of the log, written every MPC step.
struct WalkLogRow {
  double t = 0.0;               ///< time [s]
  Vec3 comRef = Vec3::Zero();   ///< p_c^r [m]
  Vec3 com = Vec3::Zero();      ///< p_c_hat, the controller's estimate [m]
  Vec3 comTrue = Vec3::Zero();  ///< the simulated robot's CoM [m]
  Vec3 zmpRef = Vec3::Zero();   ///< p_z from IS-MPC [m]
  /// The measured ZMP: the loaded feet's CoPs (simulator's contact forces) weighted by their
  /// normal forces, at the end of this MPC step; NaN if no foot carries 30 N [m].
  Vec3 zmpMeasured = Vec3::Zero();
  Vec3 swingRef = Vec3::Zero();    ///< swing-foot reference [m]
  Vec3 leftFoot = Vec3::Zero();    ///< measured left sole centre [m]
  Vec3 rightFoot = Vec3::Zero();   ///< measured right sole centre [m]
  double baseHeight = 0.0;         ///< waist height [m]
  double frictionRatio = 0.0;      ///< peak over this MPC step of the total reaction's |F_xy|/F_z
  double footFrictionRatio = 0.0;  ///< peak over this MPC step of the loaded feet's |F_xy|/F_z
  /// The ratio of the ground reaction the generated trajectory implies, |a_xy| / (a_z + g), with a
  /// IS-MPC's CoM acceleration (Eq. 10): A4 as the paper computes it (Sec. 3.5) [-].
  double gaitFrictionRatio = 0.0;
  double riserForce = 0.0;  ///< peak over this MPC step of sim::ContactReport::riserForce [N]
  double leftForce = 0.0;   ///< vertical ground reaction on the left foot [N]
  double rightForce = 0.0;  ///< vertical ground reaction on the right foot [N]
  int singleSupport = 0;    ///< 1 in single support
  int qpIterations = 0;     ///< active-set changes of the MPC's QP
  /// Tilt of each sole (left, right): angle between its normal and the vertical [rad].
  std::array<double, 2> soleTilt{0.0, 0.0};
  /// Measured CoP of each foot in its sole frame (x forward, y left) [m] (0 if unloaded).
  std::array<Vec2, 2> cop{Vec2::Zero(), Vec2::Zero()};
  /// Foot damping offsets of each ankle (x: roll, y: pitch) [rad].
  std::array<Vec2, 2> ankleOffset{Vec2::Zero(), Vec2::Zero()};
  int torqueSaturations = 0;    ///< joint-steps with a clamped servo torque during this MPC step
  double maxTorqueRatio = 0.0;  ///< peak over this MPC step of |applied torque| / limit [-]
  double maxSpeedRatio = 0.0;   ///< peak over this MPC step of |joint speed| / speed limit [-]
  double qpSolveTime = 0.0;     ///< QP wall time [s]
  gait::BoxPose box;            ///< IS-MPC's moving box: centre p_mc [m] and yaw theta_mc [rad]
  /// Ground reaction on each foot (left, right), world frame, at the end of this MPC step [N].
  std::array<Vec3, 2> footForce{Vec3::Zero(), Vec3::Zero()};
};

/// What the step adjustment did in a walk (WalkLoopOptions::stepAdjustment).
struct StepAdjustmentStats {
  int landingAdjustments = 0;     ///< landings moved (updates counted)
  int adjustedSteps = 0;          ///< steps whose landing was moved
  double maxLandingShift = 0.0;   ///< largest displacement of a landing from the plan [m]
  int advancedTouchdowns = 0;     ///< touch-downs brought forward
  double maxTimingAdvance = 0.0;  ///< the most a touch-down was brought forward [s]
  int delayedTouchdowns = 0;      ///< touch-downs put off
  double maxTimingDelay = 0.0;    ///< the most a touch-down was put off [s]
};

/// What a finished (or aborted) run amounts to.
struct WalkOutcome {
  bool fell = false;               ///< a non-foot contact with the world, or the waist too low
  std::string fallReason;          ///< what made it a fall
  double fallTime = -1.0;          ///< when [s] (-1: no fall)
  int stepsTaken = 0;              ///< steps whose single support ended with the robot standing
  std::vector<Footstep> landings;  ///< measured footsteps at each touchdown (sole centre, yaw)
  /// The simulator's sole centres and yaws at the same touch-downs (where the feet really landed;
  /// landings is where the controller believes they did).
  std::vector<Footstep> trueLandings;
  int relocalizations = 0;         ///< touch-downs at which a localization fix moved the estimate
  double maxRelocalization = 0.0;  ///< the largest drift a fix measured (moves are capped) [m]
  double maxRelocalizationYaw = 0.0;  ///< the largest yaw error a fix measured (turns capped) [rad]
  double simTime = 0.0;               ///< simulated time [s]
  /// Peak of |F_xy| / F_z of the total ground reaction (A4 as the paper checks it; see
  /// sim::ContactReport::frictionRatio), over every physics step.
  double maxFrictionRatio = 0.0;
  /// Peak of the same ratio foot by foot, over the feet carrying >= 20 % of the weight.
  double maxFootFrictionRatio = 0.0;
  /// Peak of WalkLogRow::gaitFrictionRatio: the paper's own check of A4 (Sec. 3.5), on the
  /// generated CoM trajectory.
  double maxGaitFrictionRatio = 0.0;
  double maxRiserForce = 0.0;        ///< peak of sim::ContactReport::riserForce (foot strikes) [N]
  double riserContactTime = 0.0;     ///< simulated time with a foot pushed by a riser or edge [s]
  double maxComTrackingError = 0.0;  ///< peak |p_c^r - p_c_hat| [m]
  int maxQpIterations = 0;           ///< largest QP active-set changes
  int qpFailures = 0;                ///< MPC steps whose QP was not solved to optimality
  int earlyTouchdowns = 0;           ///< steps ended by a detected contact before their T_ss
  int lateTouchdowns = 0;            ///< steps whose foot had not landed at the end of T_ss
  double maxTouchdownAdvance = 0.0;  ///< largest advance of an early touch-down [s]
  double maxTouchdownDelay = 0.0;    ///< largest delay of a late touch-down [s]
  StepAdjustmentStats stepAdjustment;  ///< what the step adjustment did
  int landingRepairs = 0;              ///< landings moved by moveLanding() (the on-line repair)
  double maxLandingRepair = 0.0;       ///< largest of those moves [m]
};

/// The off-line closed loop over one footstep plan in one scenario's world.
class WalkLoop {
 public:
  /// Builds the world, the controller and the gait generator, and places the robot in the
  /// initial stance of `plan` (feet on f^1, f^2; CoM at the generator's initial state).
  /// Throws std::runtime_error if the stance cannot be reached.
  WalkLoop(const Scenario& scenario, const sim::Robot& robot, const FootstepPlan& plan,
           const WalkLoopOptions& options = {}, const gait::GaitParams& gaitParams = {});

  /// Advances one MPC step (delta): returns false once the run is over (fell, or finished and
  /// the extra time elapsed), without stepping.
  bool stepMpc();
  /// Runs to the end; `perMpcStep` (may be empty) is called after every MPC step.
  void run(const std::function<void(const WalkLoop&)>& perMpcStep = {});

  /// True once stepMpc() would return false.
  bool done() const;
  /// The outcome so far.
  const WalkOutcome& outcome() const { return outcome_; }
  /// The log so far (reserved for the whole run at construction).
  const std::vector<WalkLogRow>& log() const { return log_; }
  /// The simulated world.
  const sim::Simulation& simulation() const { return sim_; }
  /// The walk's figures under the strict definition so far (allocates; call after the run).
  WalkQuality quality() const { return quality_.result(); }
  /// The kinematic controller's task errors at the last control step.
  const control::IkErrors& ikErrors() const { return ik_.errors(); }
  /// The gait generator.
  const gait::GaitGenerator& gaitGenerator() const { return gait_; }
  /// The plan being walked (the given one, with the swing apexes used for execution).
  const FootstepPlan& plan() const { return plan_; }
  /// Simulated time [s].
  double time() const { return sim_.time(); }
  /// Time at which the run ends if nothing fails [s].
  double endTime() const { return endTime_; }
  /// Total mass of the controller's robot model [kg].
  double robotMass() const { return kinematics_.totalMass(); }
  /// When step `step` of plan() (index into its steps) lifts off, on the loop's clock: the gait
  /// generator's first step time plus t_s^(step+1) [s].
  double stepStart(std::size_t step) const {
    return gait_.firstStepTime() + plan_.startTime(step + 1);
  }

  // ---- the on-line case (paper Sec. 4.1, Fig. 14; pipeline::OnlineWalk) ----
  /// Replaces the steps of plan() that have not begun by those of `next`, whose initial stance
  /// (f^1, f^2) must be the stance the robot reaches when the step in progress ends (same feet,
  /// positions within 1 mm); its first step begins at `startTime` [s] (>= nextStepStart() and the
  /// gait generator's time), its swings re-deformed on `map` (the planner's M_z^j, unknown cells
  /// ignored). Allocates (called at step boundaries, not in the 10 ms loop). Throws
  /// std::invalid_argument if the stance or the times do not fit.
  void replacePlan(const FootstepPlan& next, double startTime, const ElevationMap& map);
  /// A localization's fix (Sec. 3.4, A3): the world pose of the head frame (control::Frame::Head;
  /// position [m], rotation world from frame). Through the encoders' kinematics from the head
  /// to the more loaded sole, it says where that sole is; the horizontal difference to where the
  /// leg odometry has it is the odometry's drift, by which the estimate's world moves at the next
  /// touch-down (the new support foot is latched where the localization says it is), so that
  /// footsteps planned in the world land there. Ignored with the ground-truth state.
  void relocalize(const Vec3& headPosition, const Eigen::Matrix3d& headRotation);
  /// Moves the landing of the step in progress by `delta` [m] horizontally from where it is now
  /// (its height and yaw kept): the swing reference blends to it, IS-MPC's footstep and plan()
  /// follow. The on-line landing repair (OnlineWalk) calls it when the newest map shows the
  /// landing off its ground. False, and nothing moved, outside a single support or less than
  /// kMinLandingMoveTime before the touch-down. Allocates nothing.
  bool moveLanding(const Vec2& delta);
  /// The shortest time before the touch-down at which moveLanding() still moves the landing [s].
  static constexpr double kMinLandingMoveTime = 0.2;
  /// Sets the kinematic controller's neck yaw and pitch setpoints [rad] (gaze, Sec. 4.4).
  void setNeckSetpoint(double yaw, double pitch) {
    ref_.neckYaw = yaw;
    ref_.neckPitch = pitch;
  }
  /// Steps of plan() whose lift-off has happened.
  std::size_t stepsBegun() const { return schedule_.nextStep; }
  /// t_s of the next step of plan() to begin; the end of the last step once all have begun [s].
  double nextStepStart() const { return schedule_.nextStepStart; }
  /// True during a step's single support.
  bool swinging() const { return schedule_.swinging; }
  /// The step sequence being executed (anchors at the measured touch-downs, the step in progress).
  const StepSchedule& schedule() const { return schedule_; }
  /// The simulated world, writable (moving obstacles advance with simulated time).
  sim::Simulation& mutableSimulation() { return sim_; }

 private:
  // The constructor, with the scenario's elevation map built once.
  WalkLoop(const Scenario& scenario, const ElevationMap& map, const sim::Robot& robot,
           const FootstepPlan& plan, const WalkLoopOptions& options,
           const gait::GaitParams& gaitParams);
  void controlStep(const gait::GaitSample& g, double tau);
  // Refreshes estimate_ and soles_: from the sensors through the estimator, or the simulator.
  void sense();
  // The flat-foot attitude aid (WalkLoopOptions::flatFootTiltGain).
  void flatFootTilt();
  // Latches a sole in contact for the leg odometry: relative to the other sole if it stands, on
  // the nearest patch's height at a touch-down (touchDown), keeping its latched height otherwise.
  void latchSole(Foot foot, const std::array<bool, 2>& contact, bool touchDown);
  void advanceStep(double t);
  // The swing-foot feedback's shift of the controller's target (WalkLoopOptions) [m].
  Vec3 swingFeedback(Foot foot, const Vec3& reference) const;
  /// The rotation vector from the estimated sole `side` to the controller model's [rad]; the
  /// model must be posed at qModel_ (kinematics_.setConfiguration).
  Vec3 soleRotationToModel(std::size_t side) const;
  /// The swing sole's target tilt (FootReference::tilt) from its measured roll and pitch; the
  /// model posed at qModel_.
  Vec2 swingTiltFeedback(Foot foot) const;
  /// Turns the swing target by the support sole's tilt (WalkLoopOptions::supportTiltCompensation);
  /// the model posed at qModel_.
  void compensateSupportTilt(Foot swingFoot);
  // The landed foot's pose for its anchor; offSchedule: early or late (contactSwitch), at the
  // sole's measured height instead of the patch's.
  Footstep measuredLanding(const SwingTrajectory& step, bool offSchedule = false);
  void checkContacts();
  void recordQuality();
  void applyPushes();
  // Step adjustment (WalkLoopOptions::stepAdjustment), before the MPC step at gait_.time().
  void adjustStep();
  // Puts the touch-down of the step in progress off so that the support foot `support` takes
  // `excess` [m] of DCM error pointing away from where the plan's ZMP goes next, `remaining` [s]
  // before the planned touch-down; by at most maxDelay per step in all.
  void delayTouchdown(const Vec2& excess, const Footstep& support, double remaining);
  // The time the log is reserved for: the run's end plus every delay it may get [s].
  double logSpan() const;
  // Moves the landing of the step in progress to its planned footstep + `shift` [m] (a total,
  // not an increment) from `t` [s]: swing reference, IS-MPC's footstep and plan_.
  void shiftLandingTo(const Vec2& shift, double t);
  // Fades the multi-body CoM compensation out over 0.2 s from `t` [s] (its timing changed).
  void fadeComShift(double t);
  Footstep recordTouchdown(Foot foot);
  void dampFeet(const gait::GaitSample& g, bool singleSupport, Foot swingFoot);
  void stabilize(const gait::GaitSample& g, double tau, bool singleSupport, Foot swingFoot);
  // Adds an (x: roll, y: pitch) offset [rad] and its rate [rad/s] to foot's (0 left) ankle servos.
  void offsetAnkle(std::size_t foot, const Vec2& offset, const Vec2& rate);
  void planZmpCompensation(double horizon);
  // Rolls the motion out on the controller's model for n MPC steps from the present state (CoM
  // reference shifted by comShift if given), calling perSample(k, sample, schedule, q, v).
  template <typename PerSample>
  void rollOut(std::size_t n, const std::vector<Vec2>* comShift, PerSample&& perSample);
  // Lengthens the single supports of the steps from `firstStep` on whose rolled-out joint rates
  // exceed retimeTarget of the speed limits; rebuildGait() makes gait_ follow plan_ anew.
  void retimeForJointSpeeds(const ElevationMap& map, std::size_t firstStep,
                            const std::function<void()>& rebuildGait);
  // `plan` with safe apexes and, with smoothSwing, every step's profile appended to `profiles`
  // and its T_ss retimed; `map` is the world (or the planner's map) the swings must clear.
  static FootstepPlan prepareSteps(const FootstepPlan& plan, const ElevationMap& map,
                                   const FootGeometry& foot, const WalkLoopOptions& options,
                                   std::vector<SwingHeightProfile>& profiles);

  // Per step of plan_, the height profile it is executed with (empty: the trajectory's z);
  // declared before plan_, which is built together with it.
  std::vector<SwingHeightProfile> profiles_;
  FootstepPlan plan_;
  WalkLoopOptions options_;
  sim::Simulation sim_;
  sim::MujocoKinematicModel kinematics_;
  sim::SimulatorStateEstimator estimator_;
  // The robot's own view (groundTruthState false): sensors, contact detector, base estimator on
  // a kinematic model of its own.
  sim::MujocoKinematicModel estimatorKinematics_;
  sim::RobotSensors sensors_;
  control::SensorReadings readings_;
  control::ContactDetector contactDetector_;
  control::FloatingBaseEstimator baseEstimator_;
  // What the controller knows of each sole (0 left, 1 right) at this control step: its pose
  // [m] and the ground's wrench on it in the sole frame, about its centre [N, N m].
  struct SoleView {
    Vec3 position = Vec3::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  };
  std::array<SoleView, 2> soles_{};
  std::array<control::FootWrench, 2> wrenches_{};
  std::array<double, 2> footYaw_{};  // each sole's yaw latched at its touch-down [rad]
  double lateBy_ = 0.0;              // how late the touch-down in progress is [s] (0: not late)
  bool lateStep_ = false;            // the step in progress has been late
  sim::GravityCompensation gravity_;
  control::WholeBodyIk ik_;
  gait::GaitGenerator gait_;
  control::RobotStateEstimate estimate_;
  control::RobotStateEstimate truth_;  // the simulator's state, for the log
  control::IkReference ref_;
  Eigen::VectorXd qModel_, qNext_;        // the controller's configuration q^r (nq)
  Eigen::VectorXd qCommand_, qdCommand_;  // the controller's joint commands (jointCount)
  Eigen::VectorXd qServo_, qdServo_;      // sent to the servos: the above + foot damping
  control::FootDamping footDamping_;
  control::Stabilizer stabilizer_;
  control::StabilizerInput stabilizerIn_;
  FootGeometry foot_;  // the sole
  // R1 of moved landings (step adjustment) on the scenario's map, the sole enlarged by
  // landingMargin; null without step adjustment.
  std::unique_ptr<planning::FeasibilityChecker> footholds_;
  std::size_t adjustedStep_ = static_cast<std::size_t>(-1);  // last step counted as adjusted
  // The last step whose touch-down was put off, and by how much so far [s].
  std::size_t delayedStep_ = static_cast<std::size_t>(-1);
  double stepDelay_ = 0.0;
  Vec2 drift_ = Vec2::Zero();       // the leg odometry's drift by the last localization fix [m]
  double yawDrift_ = 0.0;           // the estimate's yaw error by the same fix [rad]
  Vec3 driftPivot_ = Vec3::Zero();  // the estimated sole the fix was of [m]
  bool driftMeasured_ = false;      // a fix came since the last touch-down
  double nextFix_ = 0.0;            // when the next localization fix is due (localizationRate) [s]
  std::array<int, 2> ankleRoll_{}, anklePitch_{};  // joint indices (left, right)
  long saturationsBefore_ = 0;
  double endTime_ = 0.0;
  double bottom_ = 0.0;  // lowest z of the world's solids [m]
  double controlDt_ = 0.0;
  double eta_ = 3.6;
  double stepFriction_ = 0.0, stepFootFriction_ = 0.0, stepRiserForce_ = 0.0;
  double stepTorqueRatio_ = 0.0, stepSpeedRatio_ = 0.0;
  // Re-anchoring: where each foot stands, as measured at its touch-down (x, y, yaw; z from the
  // plan, the patch height), and the step in progress with its swing trajectory re-based to
  // start from the measured footstep (its profile points into profiles_).
  StepSchedule schedule_;
  double timeShift_ = 0.0;        // t_s^j - firstStepTime - plan_.startTime(j) (replacePlan) [s]
  Vec3 swingRef_ = Vec3::Zero();  // the swing foot's executed reference [m]
  sim::ContactReport lastContacts_;
  // Multi-body ZMP compensation: the CoM shift (and its rate) to add to the reference at the MPC
  // samples t = comShiftStart_ + k delta (empty: none).
  sim::CentroidalMomentum momentum_;
  std::vector<Vec2> comShift_, comShiftRate_;
  // The CoM height schedule (comHeightScheduleWindow) and its rate at the same samples [m, m/s].
  std::vector<double> comHeightShift_, comHeightShiftRate_;
  double comShiftStart_ = 0.0;  // [s]
  // The index in comShift_ of the MPC sample at t [s] (may lie outside it).
  long comShiftIndex(double t) const {
    return std::lround((t - comShiftStart_) / gait_.params().delta);
  }
  std::vector<WalkLogRow> log_;
  WalkOutcome outcome_;
  WalkQualityMonitor quality_;
};

}  // namespace wos::pipeline
