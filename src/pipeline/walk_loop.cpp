#include "wos/pipeline/walk_loop.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "wos/core/angles.hpp"
#include "wos/pipeline/zmp_compensation.hpp"
#include "wos/sim/scene.hpp"
#include "wos/sim/standing.hpp"

namespace wos::pipeline {

namespace {

using Mat3 = Eigen::Matrix3d;

// The controller's settings for the robot: its neck joints (the profile's), and its shoulder
// rolls left out of the level-1 tasks if the walk keeps the arms close to the body.
control::IkSettings ikSettingsFor(const control::IkSettings& s,
                                  const control::KinematicModel& model, const RobotProfile& profile,
                                  bool armsHoldPosture) {
  control::IkSettings out = sim::withNeckJoints(s, model, profile);
  if (!armsHoldPosture) return out;
  for (const std::string& name : profile.shoulderRoll)
    if (const int j = model.jointIndex(name); j >= 0) out.postureOnlyJoints.push_back(j);
  return out;
}

// IS-MPC's parameters for a robot `lengthScale` times hrp4like's size (Simulation::lengthScale):
// eta = sqrt(g / h) with h the CoM height, so eta / sqrt(lengthScale).
gait::GaitParams gaitForRobot(gait::GaitParams p, double lengthScale) {
  if (lengthScale != 1.0) p.eta /= std::sqrt(lengthScale);
  return p;
}

sim::SimulationOptions simulationOptions(const WalkLoopOptions& o, const Scenario& scenario) {
  sim::SimulationOptions s;
  s.timestep = o.physicsStep;
  s.contact = o.contact;
  if (scenario.friction) s.contact.friction = *scenario.friction;
  if (o.frictionOverride > 0.0) s.contact.friction = o.frictionOverride;
  s.armatureScale = o.armatureScale;
  s.modelErrorSeed = o.modelErrorSeed;
  s.heavySoles = o.heavySoles;
  return s;
}

Vec3 sitePosition(const sim::Simulation& sim, control::Frame f) {
  return sim.framePosition(f);
}

Mat3 soleRotation(const sim::Simulation& sim, control::Frame f) {
  return sim.frameRotation(f);
}

// The yaw of a rotation (world from frame) [rad].
double yawOf(const Mat3& r) {
  return std::atan2(r(1, 0), r(0, 0));
}

// The sole frame of foot index i (0 left, 1 right).
control::Frame soleFrameOf(std::size_t i) {
  return i == 0 ? control::Frame::LeftSole : control::Frame::RightSole;
}

// The CoM reference tau [s] after the MPC sample g: Eq. (10) integrated with the sample's
// acceleration (p + v tau + a tau^2 / 2), and its velocity.
Vec3 comReferenceAt(const gait::GaitSample& g, double tau) {
  return g.com + g.comVel * tau + 0.5 * g.comAcc * tau * tau;
}
Vec3 comReferenceVelocityAt(const gait::GaitSample& g, double tau) {
  return g.comVel + g.comAcc * tau;
}

// A foot bearing less vertical force than this is not a support [N].
constexpr double kLoadedForce = 30.0;

// The contact detector's settings for this robot: the given thresholds, its weight and sole.
control::ContactDetectorSettings detectorSettings(control::ContactDetectorSettings s, double weight,
                                                  const FootGeometry& sole) {
  s.weight = weight;
  s.sole = sole;
  return s;
}

}  // namespace

WalkLoop::WalkLoop(const Scenario& scenario, const sim::Robot& robot, const FootstepPlan& plan,
                   const WalkLoopOptions& options, const gait::GaitParams& gaitParams)
    : WalkLoop(scenario, buildElevationMap(scenario), robot, plan, options, gaitParams) {}

WalkLoop::WalkLoop(const Scenario& scenario, const ElevationMap& map, const sim::Robot& robot,
                   const FootstepPlan& plan, const WalkLoopOptions& options,
                   const gait::GaitParams& gaitParams)
    : plan_(prepareSteps(plan, map, robot.sole ? *robot.sole : scenario.foot, options, profiles_)),
      options_(options),
      sim_(scenario, robot, simulationOptions(options, scenario)),
      kinematics_(sim_.controllerModel(), sim_.layout()),
      estimator_(sim_),
      estimatorKinematics_(sim_.controllerModel(), sim_.layout()),
      sensors_(sim_, options.sensors),
      contactDetector_(
          detectorSettings(options.contactDetection, sim_.weight(), sim_.layout().commonSole())),
      baseEstimator_(estimatorKinematics_, options.baseEstimator),
      gravity_(sim_.controllerModel(), sim_.layout()),
      ik_(kinematics_, sim::nominalPosture(kinematics_, sim_.profile()),
          ikSettingsFor(options.ik, kinematics_, sim_.profile(), options.armsHoldPosture)),
      gait_(plan_, gaitForRobot(gaitParams, sim_.lengthScale())),
      footDamping_(options.footDampingSettings),
      stabilizer_(options.stabilizerSettings),
      foot_(sim_.layout().commonSole()),
      momentum_(sim_.controllerModel(), sim_.layout()),
      quality_(sim_.weight(), sim_.layout().jointNames, options.quality) {
  controlDt_ = options.physicsStep * options.physicsStepsPerControl;
  eta_ = gait_.params().eta;
  options_.minBaseHeight *= sim_.lengthScale();
  if (std::abs(controlDt_ * options.controlStepsPerMpc - gaitParams.delta) > 1e-9) {
    throw std::invalid_argument("walk loop: control step x steps per MPC must equal delta");
  }
  if (plan.footsteps.size() < 2) throw std::invalid_argument("walk loop: plan has no stance");
  if (options.stabilizer && options.footDamping)
    throw std::invalid_argument(
        "walk loop: the stabiliser and foot damping act on the same ankle joints; turn one off");
  if (!std::isfinite(options.supportTiltCompensation) || options.supportTiltCompensation < 0.0 ||
      !std::isfinite(options.supportTiltDeadband) || options.supportTiltDeadband < 0.0)
    throw std::invalid_argument(
        "walk loop: supportTiltCompensation and supportTiltDeadband must be finite and >= 0");
  if (!std::isfinite(options.localizationRate) || options.localizationRate < 0.0 ||
      !std::isfinite(options.maxRelocalizationStep) || !(options.maxRelocalizationStep > 0.0) ||
      !std::isfinite(options.maxRelocalizationYawStep) || options.maxRelocalizationYawStep < 0.0)
    throw std::invalid_argument(
        "walk loop: localizationRate must be finite and >= 0, maxRelocalizationStep finite and "
        "> 0, maxRelocalizationYawStep finite and >= 0");
  Stance stance{plan.footsteps[0], plan.footsteps[1]};
  const sim::StandingResult standing =
      sim::standingConfiguration(kinematics_, stance, gait_.state().com, sim_.profile());
  if (!standing.converged) {
    throw std::runtime_error(
        "walk loop: the initial stance is out of the robot's reach (CoM error " +
        std::to_string(standing.comError) + " m, foot error " + std::to_string(standing.footError) +
        " m)");
  }
  sim_.setState(standing.q, Eigen::VectorXd::Zero(kinematics_.nv()));
  const int nj = sim_.layout().jointCount;
  qModel_ = standing.q;
  qNext_ = standing.q;
  qCommand_ = standing.q.tail(nj);
  qdCommand_ = Eigen::VectorXd::Zero(nj);
  qServo_ = qCommand_;
  qdServo_ = qdCommand_;
  for (std::size_t i = 0; i < 2; ++i) {
    ankleRoll_[i] = kinematics_.jointIndex(sim_.profile().ankleRoll[i]);
    anklePitch_[i] = kinematics_.jointIndex(sim_.profile().anklePitch[i]);
    if (ankleRoll_[i] < 0 || anklePitch_[i] < 0)
      throw std::runtime_error("walk loop: robot model lacks the ankle joints");
  }
  // The kinematic controller keeps every joint within a fraction of its speed limit, leaving the
  // servos the rest for their tracking error.
  ik_.setJointRateLimits(options.jointRateFraction * sim_.speedLimits());
  // The robot starts standing on both feet, its configuration known (as after a calibration).
  contactDetector_.reset(true, true);
  baseEstimator_.reset(sim_.time(), standing.q, {true, true});
  for (std::size_t i = 0; i < 2; ++i) {
    // The stance's soles rest on their patches: the leg odometry's anchors at the plan's heights.
    const Footstep& f = plan.footsteps[i];
    Vec3 anchor = baseEstimator_.footAnchor(f.foot);
    anchor.z() = f.position.z();
    baseEstimator_.setFootAnchor(f.foot, anchor);
    footYaw_[StepSchedule::side(f.foot)] = f.theta;
  }
  sense();
  estimator_.estimate(truth_);  // sized here: the loop allocates nothing
  schedule_ = StepSchedule::atStance(plan, gait_.firstStepTime());
  bottom_ = sim::sceneBottom(scenario);
  endTime_ = gait_.restTime() + gaitParams.settleDuration + options.extraTime;
  if (options.retimeIterations > 0) {
    retimeForJointSpeeds(map, 0, [this] {
      gait_ = gait::GaitGenerator(plan_, gait_.params());
      schedule_ = StepSchedule::atStance(plan_, gait_.firstStepTime());
    });
  }
  if (options.stepAdjustment) {
    const std::string err = options.stepAdjustmentSettings.validate();
    if (!err.empty()) throw std::invalid_argument("walk loop: step adjustment: " + err);
    planning::PlannerParameters r1;
    r1.footprintMargin = options.landingMargin;
    r1.heightTolerance = 0.005;
    footholds_ = std::make_unique<planning::FeasibilityChecker>(
        std::make_shared<const ElevationMap>(map), r1, scenario.foot);
  }
  log_.reserve(static_cast<std::size_t>(logSpan() / gaitParams.delta) + 16);
  outcome_.landings.reserve(plan.footsteps.size() + 4);
  outcome_.trueLandings.reserve(plan.footsteps.size() + 4);
  if (options.multibodyZmpCompensation) planZmpCompensation(0.0);
}

bool WalkLoop::done() const {
  return outcome_.fell || time() >= endTime_ - 1e-9;
}

void WalkLoop::run(const std::function<void(const WalkLoop&)>& perMpcStep) {
  while (stepMpc()) {
    if (perMpcStep) perMpcStep(*this);
  }
}

bool WalkLoop::stepMpc() {
  if (done()) return false;
  if (footholds_) adjustStep();
  const gait::GaitSample& g = gait_.step();
  if (g.qpStatus != qp::QpStatus::Optimal) ++outcome_.qpFailures;
  outcome_.maxQpIterations = std::max(outcome_.maxQpIterations, g.qpIterations);
  stepFriction_ = 0.0;
  stepFootFriction_ = 0.0;
  stepRiserForce_ = 0.0;
  stepTorqueRatio_ = 0.0;
  stepSpeedRatio_ = 0.0;
  const double gaitFriction = g.comAcc.head<2>().norm() / std::max(g.comAcc.z() + kGravity, 1e-9);
  outcome_.maxGaitFrictionRatio = std::max(outcome_.maxGaitFrictionRatio, gaitFriction);
  const Vec3 comRef = g.com;
  for (int s = 0; s < options_.controlStepsPerMpc && !outcome_.fell; ++s) {
    controlStep(g, s * controlDt_);
  }
  if (options_.localizationRate > 0.0 && time() >= nextFix_ - 1e-9) {
    relocalize(sim_.framePosition(control::Frame::Head), sim_.frameRotation(control::Frame::Head));
    nextFix_ = time() + 1.0 / options_.localizationRate;
  }

  WalkLogRow row;
  row.t = g.t;
  row.comRef = comRef;
  row.com = estimate_.com;
  if (options_.groundTruthState) {
    row.comTrue = estimate_.com;
  } else {
    estimator_.estimate(truth_);
    row.comTrue = truth_.com;
  }
  row.zmpRef = g.zmp;
  row.swingRef = schedule_.swinging ? swingRef_ : g.swing.position;
  row.leftFoot = sitePosition(sim_, control::Frame::LeftSole);
  row.rightFoot = sitePosition(sim_, control::Frame::RightSole);
  row.baseHeight = sim_.baseHeight();
  row.frictionRatio = stepFriction_;
  row.footFrictionRatio = stepFootFriction_;
  row.gaitFrictionRatio = gaitFriction;
  row.riserForce = stepRiserForce_;
  const sim::ContactReport c = sim_.contacts();
  row.leftForce = c.footForce[0].z();
  row.rightForce = c.footForce[1].z();
  row.footForce = c.footForce;
  row.box = g.box;
  row.singleSupport = g.singleSupport ? 1 : 0;
  row.qpIterations = g.qpIterations;
  row.qpSolveTime = g.qpSolveTime;
  Vec3 zmpSum = Vec3::Zero();
  double fzSum = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const control::Frame frame = soleFrameOf(i);
    const Mat3 r = soleRotation(sim_, frame);
    row.soleTilt[i] = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
    const Vec3 f = r.transpose() * c.footForce[i], m = r.transpose() * c.footMoment[i];
    if (f.z() > kLoadedForce) {
      row.cop[i] = Vec2(-m.y() / f.z(), m.x() / f.z());
      // The foot's CoP in the world, weighted by its normal force: the measured ZMP.
      zmpSum += f.z() * (sitePosition(sim_, frame) + r * Vec3(row.cop[i].x(), row.cop[i].y(), 0));
      fzSum += f.z();
    }
    row.ankleOffset[i] =
        options_.stabilizer
            ? (i == 0 ? stabilizer_.output().left : stabilizer_.output().right).ankleOffset
            : footDamping_.offset(static_cast<int>(i));
  }
  row.zmpMeasured = fzSum > 0.0 ? Vec3(zmpSum / fzSum) : Vec3::Constant(std::nan(""));
  row.torqueSaturations = static_cast<int>(sim_.torqueSaturations() - saturationsBefore_);
  row.maxTorqueRatio = stepTorqueRatio_;
  row.maxSpeedRatio = stepSpeedRatio_;
  saturationsBefore_ = sim_.torqueSaturations();
  if (log_.size() < log_.capacity()) log_.push_back(row);
  outcome_.simTime = time();
  return true;
}

void WalkLoop::sense() {
  if (options_.groundTruthState) {
    estimator_.estimate(estimate_);
    for (std::size_t i = 0; i < 2; ++i) {
      SoleView& s = soles_[i];
      s.position = sitePosition(sim_, soleFrameOf(i));
      s.rotation = soleRotation(sim_, soleFrameOf(i));
      wrenches_[i].force = s.rotation.transpose() * lastContacts_.footForce[i];
      wrenches_[i].moment = s.rotation.transpose() * lastContacts_.footMoment[i];
    }
    // The contact detector on the exact wrenches, for the support switch (the only reader here).
    if (options_.contactSwitch) contactDetector_.update(sim_.time(), wrenches_);
    return;
  }
  // The sensors of the last physics step, the contact flags from the measured normal forces,
  // the floating base from the IMU, the encoders and the leg odometry of the feet in contact.
  sensors_.read(readings_);
  wrenches_ = readings_.feet;
  const int events = contactDetector_.update(readings_.time, wrenches_);
  const std::array<bool, 2> contact = contactDetector_.contacts();
  baseEstimator_.update(readings_, contact);
  for (int e = 0; e < events; ++e) {
    const control::ContactEvent& ev = contactDetector_.events()[static_cast<std::size_t>(e)];
    if (ev.type != control::ContactEvent::Type::TouchDown) continue;
    if (driftMeasured_) {
      // The localization's fix: the estimate's world moves by the drift (at most
      // maxRelocalizationStep) before the new support foot is latched (relative to the other
      // foot, which moves with it).
      Vec2 move = drift_;
      const double n = move.norm();
      if (n > options_.maxRelocalizationStep) move *= options_.maxRelocalizationStep / n;
      baseEstimator_.translate(Vec3(move.x(), move.y(), 0.0));
      // The yaw about the fixed sole (moved with the estimate), so that its fix stays exact; the
      // latched soles' yaws turn with it.
      const double turn = std::clamp(yawDrift_, -options_.maxRelocalizationYawStep,
                                     options_.maxRelocalizationYawStep);
      if (turn != 0.0) {
        baseEstimator_.rotateYaw(turn, driftPivot_ + Vec3(move.x(), move.y(), 0.0));
        for (double& y : footYaw_) y += turn;
      }
      outcome_.maxRelocalizationYaw = std::max(outcome_.maxRelocalizationYaw, std::abs(yawDrift_));
      ++outcome_.relocalizations;
      outcome_.maxRelocalization = std::max(outcome_.maxRelocalization, n);
      driftMeasured_ = false;
    }
    latchSole(ev.foot, contact, true);
  }
  if (options_.relatchLighterSole && contact[0] && contact[1] &&
      baseEstimator_.anchored(Foot::Left) && baseEstimator_.anchored(Foot::Right)) {
    // In double support the lighter sole may still slide (its load builds up or fades): it is
    // re-latched where the kinematics put it relative to the more loaded one, so that its slide
    // does not move the leg odometry's world.
    const Foot lighter =
        wrenches_[0].normalForce() < wrenches_[1].normalForce() ? Foot::Left : Foot::Right;
    latchSole(lighter, contact, false);
  }
  if (options_.flatFootTiltGain > 0.0) flatFootTilt();
  estimate_ = baseEstimator_.state();
  estimatorKinematics_.setConfiguration(estimate_.q);
  for (std::size_t i = 0; i < 2; ++i) {
    const control::Pose pose = estimatorKinematics_.framePose(soleFrameOf(i));
    soles_[i].position = pose.position;
    soles_[i].rotation = pose.rotation;
  }
}

void WalkLoop::latchSole(Foot foot, const std::array<bool, 2>& contact, bool touchDown) {
  // Leg odometry from foot to foot: a sole is latched where the kinematics put it relative to
  // the other foot, if that one stands (its latched pose), not where the filtered base puts it
  // (the filter's lag would add to every step). It is flat on a patch of the known world, whose
  // height replaces z.
  const std::size_t side = StepSchedule::side(foot), other = 1 - side;
  const Foot otherFoot = other == 0 ? Foot::Left : Foot::Right;
  const control::Frame frame = control::soleFrame(foot);
  const control::Frame otherFrame = control::soleFrame(otherFoot);
  const control::Pose pose = estimatorKinematics_.framePose(frame);
  Vec3 anchor = baseEstimator_.footAnchor(foot);
  double yaw = yawOf(pose.rotation);
  if (contact[other] && baseEstimator_.anchored(otherFoot)) {
    const control::Pose o = estimatorKinematics_.framePose(otherFrame);
    // The offset between the soles, turned by the other foot's latched-yaw error.
    const double dyaw = footYaw_[other] - yawOf(o.rotation);
    const Eigen::Matrix2d turn = Eigen::Rotation2Dd(dyaw).toRotationMatrix();
    const Vec3 latched = baseEstimator_.footAnchor(otherFoot);
    anchor.head<2>() = latched.head<2>() + turn * (pose.position - o.position).head<2>();
    anchor.z() = latched.z() + (pose.position - o.position).z();
    yaw += dyaw;
  }
  if (!touchDown) {
    anchor.z() = baseEstimator_.footAnchor(foot).z();  // a re-latch keeps its patch's height
  } else if (schedule_.swinging && schedule_.swing.from.foot == foot) {
    // Of the swing's two patches (the one it left, the one it lands on), the nearer to the
    // kinematics' height: a swing foot that touches down again on its own patch at lift-off is
    // not latched at the target's (6 cm up on Rod 1: the walk fell).
    const double target = schedule_.swing.to.position.z();
    const double from = schedule_.swing.from.position.z();
    anchor.z() = std::abs(anchor.z() - target) <= std::abs(anchor.z() - from) ? target : from;
  } else {
    anchor.z() = schedule_.anchor[side].position.z();  // the patch it stands on
  }
  baseEstimator_.setFootAnchor(foot, anchor);
  footYaw_[side] = yaw;
}

void WalkLoop::flatFootTilt() {
  // The most loaded foot, if it carries over a third of the weight with its CoP inside the sole
  // shrunk by copMargin: flat on its patch, so its estimated tilt is the base's attitude error.
  const double hx = std::max(0.0, 0.5 * foot_.length - options_.copMargin);
  const double hy = std::max(0.0, 0.5 * foot_.width - options_.copMargin);
  int best = -1;
  double load = sim_.weight() / 3.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const control::FootWrench& w = wrenches_[i];
    Vec2 cop;
    if (!contactDetector_.contacts()[i] || w.normalForce() <= load || !w.centerOfPressure(cop) ||
        std::abs(cop.x()) > hx || std::abs(cop.y()) > hy)
      continue;
    best = static_cast<int>(i);
    load = w.normalForce();
  }
  if (best < 0) return;
  // The estimator's model holds the estimated attitude and the encoders' joint angles.
  const auto foot = static_cast<std::size_t>(best);
  const Mat3 r = estimatorKinematics_.framePose(soleFrameOf(foot)).rotation;
  // Flat, with the yaw latched at its touch-down: corrects the gyro's yaw drift as well.
  const Mat3 flat = Eigen::AngleAxisd(footYaw_[foot], Vec3::UnitZ()).toRotationMatrix();
  const Eigen::AngleAxisd error(Mat3(flat * r.transpose()));
  const double fraction = std::min(1.0, options_.flatFootTiltGain * controlDt_);
  baseEstimator_.setOrientation(
      Mat3(Eigen::AngleAxisd(fraction * error.angle(), error.axis()).toRotationMatrix() *
           baseEstimator_.orientation()));
}

void WalkLoop::controlStep(const gait::GaitSample& g, double tau) {
  const double t = g.t + tau;
  sense();
  // The CoM reference between MPC samples: Eq. (10) integrated with the sample's acceleration.
  ref_.comPosition = comReferenceAt(g, tau);
  ref_.comVelocity = comReferenceVelocityAt(g, tau);
  outcome_.maxComTrackingError =
      std::max(outcome_.maxComTrackingError, (ref_.comPosition - estimate_.com).norm());
  // Feedback (Sec. 3.1): the horizontal error of the divergent component of motion
  // xi = p_c + p_c_dot / eta, measured by the state estimator, shifts the controller's CoM target.
  if (options_.dcmFeedbackGain > 0.0) {
    const Vec3 eXi =
        (ref_.comPosition - estimate_.com) + (ref_.comVelocity - estimate_.comVelocity) / eta_;
    ref_.comPosition.head<2>() += options_.dcmFeedbackGain * eXi.head<2>();
  }
  if (!comShift_.empty()) {
    // The multi-body ZMP compensation (planZmpCompensation): a feed-forward added after the DCM
    // feedback, which keeps measuring the error to IS-MPC's point-mass reference (with the
    // shift inside that error, 11 of the 25 walks of docs/benchmarks.md fell at once). Only the
    // position target moves (adding the shift's rate to the velocity target measured no better).
    const long k = comShiftIndex(g.t);
    if (k >= 0 && k < static_cast<long>(comShift_.size())) {
      const auto i = static_cast<std::size_t>(k);
      ref_.comPosition.head<2>() += comShift_[i] + comShiftRate_[i] * tau;
      if (i < comHeightShift_.size()) {
        ref_.comPosition.z() += comHeightShift_[i] + comHeightShiftRate_[i] * tau;
        ref_.comVelocity.z() += comHeightShiftRate_[i];
      }
    }
  }
  advanceStep(t);
  const bool singleSupport = schedule_.swinging;
  const Foot swingFoot = schedule_.swing.from.foot;
  // The swing foot follows the plan's trajectory phi^j, re-based to lift off from where the foot
  // actually stands and to land on the planned footstep f^(j+2); a foot on the ground holds the
  // pose it was measured at when it touched down.
  ref_.left.tilt.setZero();
  ref_.right.tilt.setZero();
  // The controller's model posed at q^r once for the sole comparisons below (swing tilt feedback,
  // support-tilt compensation), only when one of them runs.
  bool modelPosed = false;
  const auto poseModel = [&] {
    if (!modelPosed) kinematics_.setConfiguration(qModel_);
    modelPosed = true;
  };
  if (const control::FootReference* s = schedule_.footReferences(t, ref_)) {
    if (lateBy_ > 0.0) {
      // A late touch-down: the foot goes on down at the touch-down speed until it lands.
      control::FootReference& f = schedule_.swing.from.foot == Foot::Left ? ref_.left : ref_.right;
      f.position.z() -= options_.swingLimits.touchdownSpeed * lateBy_;
      f.velocity.setZero();
      f.velocity.z() = -options_.swingLimits.touchdownSpeed;
      f.yawRate = 0.0;
    }
    swingRef_ = s->position;
    // Swing-foot feedback: the servos' tracking error of the measured sole, which the
    // controller's model does not see, shifts the model's swing-foot target.
    if (options_.swingFeedbackGain > 0.0) {
      control::FootReference& f = schedule_.swing.from.foot == Foot::Left ? ref_.left : ref_.right;
      f.position += swingFeedback(schedule_.swing.from.foot, f.position);
    }
    if (options_.swingTiltFeedbackGain > 0.0) {
      control::FootReference& f = schedule_.swing.from.foot == Foot::Left ? ref_.left : ref_.right;
      poseModel();
      f.tilt = swingTiltFeedback(schedule_.swing.from.foot);
    }
  }
  // The swing foot in the support sole's frame while that sole rolls on an edge.
  if (options_.supportTiltCompensation > 0.0 && singleSupport) {
    poseModel();
    compensateSupportTilt(swingFoot);
  }
  if (options_.stabilizer) {
    // The stabiliser's foot force difference control: the support soles' height offsets.
    const control::StabilizerOutput& so = stabilizer_.output();
    if (ref_.left.inContact) ref_.left.position.z() += so.left.heightOffset;
    if (ref_.right.inContact) ref_.right.position.z() += so.right.heightOffset;
  }
  ref_.torsoYaw = g.box.yaw;
  ref_.torsoYawRate = 0.0;
  // The kinematic controller integrates its own configuration (q^r); the servos track its joints.
  const Eigen::VectorXd& v = ik_.solve(kinematics_, qModel_, qCommand_, ref_, controlDt_);
  kinematics_.integrate(qModel_, v, controlDt_, qNext_);
  const int nj = sim_.layout().jointCount;
  for (int j = 0; j < nj; ++j) {
    qNext_(7 + j) = std::clamp(qNext_(7 + j), kinematics_.jointLower(j), kinematics_.jointUpper(j));
    qCommand_(j) = qNext_(7 + j);
    qdCommand_(j) = v(6 + j);
  }
  std::swap(qModel_, qNext_);
  // Share of the weight on the left foot: all of it in single support, else where the ZMP lies
  // between the two feet.
  double leftShare = 0.5;
  if (singleSupport) {
    leftShare = swingFoot == Foot::Right ? 1.0 : 0.0;
  } else {
    const Vec2 l = ref_.left.position.head<2>(), r = ref_.right.position.head<2>();
    const double span = (l - r).squaredNorm();
    if (span > 1e-9) leftShare = std::clamp((g.zmp.head<2>() - r).dot(l - r) / span, 0.0, 1.0);
  }
  const Eigen::VectorXd& feedforward = gravity_.compute(qModel_, leftShare);
  qServo_ = qCommand_;
  qdServo_ = qdCommand_;
  if (options_.stabilizer) {
    stabilize(g, tau, singleSupport, swingFoot);
  } else if (options_.footDamping) {
    dampFeet(g, singleSupport, swingFoot);
  }
  for (int p = 0; p < options_.physicsStepsPerControl && !outcome_.fell; ++p) {
    if (!options_.pushes.empty()) applyPushes();
    sim_.stepServo(qServo_, qdServo_, feedforward);
    checkContacts();
    recordQuality();
  }
}

FootstepPlan WalkLoop::prepareSteps(const FootstepPlan& plan, const ElevationMap& map,
                                    const FootGeometry& foot, const WalkLoopOptions& options,
                                    std::vector<SwingHeightProfile>& profiles) {
  FootstepPlan out =
      options.safeApexes ? withSafeApexes(plan, map, foot, options.swingMargins) : plan;
  for (SwingTrajectory& step : out.steps) {
    SwingHeightProfile p;
    if (options.smoothSwing) {
      step.singleSupportDuration = retimedClearanceProfile(
          step, map, foot, options.swingMargins, options.swingLimits,
          std::max(options.maxSingleSupport, step.singleSupportDuration), p);
    }
    profiles.push_back(std::move(p));
  }
  return out;
}

Vec3 WalkLoop::swingFeedback(Foot foot, const Vec3& reference) const {
  const Vec3 error = reference - soles_[StepSchedule::side(foot)].position;

  Vec3 shift = options_.swingFeedbackGain * error;
  const double norm = shift.norm();
  if (norm > options_.swingFeedbackLimit) shift *= options_.swingFeedbackLimit / norm;
  return shift;
}

void WalkLoop::compensateSupportTilt(Foot swingFoot) {
  // The kinematic controller's model stands flat on its support sole (it integrates its own
  // configuration); a real sole rolled on its edge turns the whole robot with it about that
  // edge, and the swing foot misses the ground it aims at by the turn (6 cm at the planned
  // touch-down after 11 N s sideways on Spacious 4). The turn: from the estimated support sole to
  // the model's, roll and pitch only (the yaw is the odometry's).
  const std::size_t support = 1 - StepSchedule::side(swingFoot);
  Vec3 e = soleRotationToModel(support);
  e.z() = 0.0;
  const double tilt = e.norm();
  if (tilt <= options_.supportTiltDeadband) return;
  const double angle = options_.supportTiltCompensation * (tilt - options_.supportTiltDeadband);
  const Mat3 turn = Eigen::AngleAxisd(angle, e / tilt).toRotationMatrix();
  // The real robot is the model turned back by `turn` about the support sole: the world target,
  // turned by it about the estimated support sole, is where the model's foot must go for the
  // real one to reach the world target.
  control::FootReference& f = swingFoot == Foot::Left ? ref_.left : ref_.right;
  f.position += (turn - Mat3::Identity()) * (f.position - soles_[support].position);
  f.velocity = turn * f.velocity;
}

Vec3 WalkLoop::soleRotationToModel(std::size_t side) const {
  const Mat3 model = kinematics_.framePose(soleFrameOf(side)).rotation;
  return control::rotationVector(model * soles_[side].rotation.transpose());
}

Vec2 WalkLoop::swingTiltFeedback(Foot foot) const {
  // The servos' deflection of the swinging sole: the rotation from the measured sole to the
  // controller model's. Its horizontal part (roll, pitch in the world) tilts the model's target
  // the other way; it does not depend on the target (to first order), so a gain of 1 cancels it.
  const Vec3 e = soleRotationToModel(StepSchedule::side(foot));
  Vec2 tilt = options_.swingTiltFeedbackGain * e.head<2>();
  const double norm = tilt.norm();
  if (norm > options_.swingTiltFeedbackLimit) tilt *= options_.swingTiltFeedbackLimit / norm;
  return tilt;
}

void WalkLoop::advanceStep(double t) {
  lateBy_ = 0.0;
  if (options_.contactSwitch && schedule_.swinging) {
    // The support switch follows the detected contact: an early touch-down ends the step where
    // the foot landed, a late one keeps the foot descending until it lands (up to a bound).
    const Foot foot = schedule_.swing.from.foot;
    const double T = schedule_.swing.singleSupportDuration, s = schedule_.swingTime(t);
    // In contact: detected, or above the detector's touch-down force (its debounce pending).
    const std::size_t side = StepSchedule::side(foot);
    const control::ContactDetectorSettings& cd = contactDetector_.settings();
    const bool contact =
        contactDetector_.inContact(foot) || wrenches_[side].force.z() >= cd.onFraction * cd.weight;
    if (s >= (1.0 - options_.earlyTouchdownWindow) * T && s < T - StepSchedule::kEventTolerance &&
        contactDetector_.inContact(foot) &&
        (soles_[side].position - schedule_.landing().position).norm() <
            options_.earlyTouchdownDistance) {
      schedule_.touchDown(measuredLanding(schedule_.swing, true));
      ++outcome_.earlyTouchdowns;
      outcome_.maxTouchdownAdvance = std::max(outcome_.maxTouchdownAdvance, T - s);
    } else if (!contact && schedule_.touchdownDue(t) && s < T + options_.maxLateTouchdown) {
      // The servos' lag is waited out with the foot held at its landing pose; then it goes on down.
      lateBy_ = std::max(0.0, s - T - options_.lateTouchdownGrace);
      if (!lateStep_) ++outcome_.lateTouchdowns;
      lateStep_ = true;
      outcome_.maxTouchdownDelay = std::max(outcome_.maxTouchdownDelay, s - T);
      return;  // no touch-down yet, so no lift-off either
    }
  }
  const bool wasSwinging = schedule_.swinging;
  // A touch-down after a wait that lowered the foot is off schedule.
  const bool offSchedule =
      lateStep_ && options_.contactSwitch &&
      schedule_.swingTime(t) > schedule_.swing.singleSupportDuration + options_.lateTouchdownGrace;
  // Touch-down (end of single support): the landed foot is re-anchored to its measured pose.
  // Lift-off: the next step's trajectory starts from the measured footstep.
  schedule_.advance(t, plan_, profiles_, gait_.firstStepTime(), timeShift_,
                    [this, offSchedule](const SwingTrajectory& step) {
                      return measuredLanding(step, offSchedule);
                    });
  if (wasSwinging && !schedule_.swinging) lateStep_ = false;
}

Footstep WalkLoop::measuredLanding(const SwingTrajectory& step, bool offSchedule) {
  Footstep a = recordTouchdown(step.from.foot);
  // On time, the patch's height: the sole is flat on it. Early or late (contactSwitch), the
  // ground is not where the plan has it: the sole's measured height.
  if (!offSchedule) a.position.z() = step.to.position.z();
  return a;
}

void WalkLoop::replacePlan(const FootstepPlan& next, double startTime, const ElevationMap& map) {
  constexpr double kTol = 1e-3;  // [m]
  const std::size_t k = schedule_.nextStep;
  if (next.footsteps.size() < 2) throw std::invalid_argument("replacePlan: the plan has no stance");
  for (std::size_t i = 0; i < 2; ++i) {
    const Footstep& a = plan_.footsteps[k + i];
    const Footstep& b = next.footsteps[i];
    if (a.foot != b.foot || (a.position - b.position).norm() > kTol) {
      throw std::invalid_argument(
          "replacePlan: the new plan does not start from the stance reached by the current step");
    }
  }
  if (startTime < schedule_.nextStepStart - 1e-9 || startTime < gait_.time() - 1e-9) {
    throw std::invalid_argument("replacePlan: the new plan would start in the past");
  }
  profiles_.resize(k);
  FootstepPlan tail = prepareSteps(next, map, foot_, options_, profiles_);
  const gait::GaitGenerator gaitBefore = gait_;
  gait_.replacePlan(tail, startTime);
  plan_.footsteps.resize(k + 2);
  plan_.steps.resize(k);
  plan_.footsteps.insert(plan_.footsteps.end(), tail.footsteps.begin() + 2, tail.footsteps.end());
  plan_.steps.insert(plan_.steps.end(), tail.steps.begin(), tail.steps.end());
  // The step in progress (index k - 1) keeps its profile; the vector may have moved.
  schedule_.rebindProfile(profiles_);
  timeShift_ = startTime - gait_.firstStepTime() - plan_.startTime(k + 1);
  schedule_.nextStepStart = startTime;
  endTime_ = gait_.restTime() + gait_.params().settleDuration + options_.extraTime;
  if (options_.retimeIterations > 0) {
    // The new steps retimed for the joints' speed limits as at construction: the gait generator
    // is rebuilt from its state before this replacement.
    retimeForJointSpeeds(map, k, [this, &gaitBefore, k, startTime] {
      FootstepPlan retimed;
      retimed.footsteps.assign(plan_.footsteps.begin() + static_cast<long>(k),
                               plan_.footsteps.end());
      retimed.steps.assign(plan_.steps.begin() + static_cast<long>(k), plan_.steps.end());
      gait_ = gaitBefore;
      gait_.replacePlan(retimed, startTime);
    });
  }
  const std::size_t rows = static_cast<std::size_t>(logSpan() / gait_.params().delta) + 16;
  if (log_.capacity() < rows) log_.reserve(2 * rows);
  if (outcome_.landings.capacity() < plan_.footsteps.size() + 4)
    outcome_.landings.reserve(2 * plan_.footsteps.size() + 4);
  if (outcome_.trueLandings.capacity() < plan_.footsteps.size() + 4)
    outcome_.trueLandings.reserve(2 * plan_.footsteps.size() + 4);
  if (options_.multibodyZmpCompensation) planZmpCompensation(options_.compensationHorizon);
}

template <typename PerSample>
void WalkLoop::rollOut(std::size_t n, const std::vector<Vec2>* comShift, PerSample&& perSample) {
  // The loop's step schedule, executed on the plan from the loop's present state on the
  // controller's model, every delta: the same events and foot references as advanceStep() and
  // controlStep(), but each foot lands exactly on its planned footstep.
  const double delta = gait_.params().delta;
  const int nj = sim_.layout().jointCount;
  gait::GaitGenerator gait = gait_;
  control::WholeBodyIk ik = ik_;
  Eigen::VectorXd q = qModel_, qNext = qModel_;
  Eigen::VectorXd command = qCommand_;
  StepSchedule schedule = schedule_;
  control::IkReference ref = ref_;
  for (std::size_t k = 0; k < n; ++k) {
    const gait::GaitSample& g = gait.step();
    const double t = g.t;
    schedule.advance(t, plan_, profiles_, gait_.firstStepTime(), timeShift_,
                     StepSchedule::PlannedLanding{});
    ref.comPosition = g.com;
    ref.comVelocity = g.comVel;
    if (comShift != nullptr) ref.comPosition.head<2>() += (*comShift)[k];
    schedule.footReferences(t, ref);
    ref.torsoYaw = g.box.yaw;
    ref.torsoYawRate = 0.0;
    const Eigen::VectorXd& v = ik.solve(kinematics_, q, command, ref, delta);
    perSample(k, g, schedule, q, v);
    kinematics_.integrate(q, v, delta, qNext);
    for (int j = 0; j < nj; ++j) {
      qNext(7 + j) = std::clamp(qNext(7 + j), kinematics_.jointLower(j), kinematics_.jointUpper(j));
      command(j) = qNext(7 + j);
    }
    std::swap(q, qNext);
  }
  kinematics_.setConfiguration(qModel_);
}

void WalkLoop::retimeForJointSpeeds(const ElevationMap& map, std::size_t firstStep,
                                    const std::function<void()>& rebuildGait) {
  // Roll the whole motion out on the controller's model (no joint-rate bound in the IK), find
  // each step's peak joint rate over its speed limit, from its lift-off to the next lift-off, and
  // lengthen the single support of the steps beyond the target, recomputing their swing profiles;
  // repeat on the retimed plan.
  const double delta = gait_.params().delta;
  const Eigen::VectorXd& limits = sim_.speedLimits();
  const int nj = sim_.layout().jointCount;
  const Eigen::VectorXd unbounded = Eigen::VectorXd::Constant(nj, 1e9);
  std::vector<double> peak(plan_.steps.size());
  for (int iteration = 0; iteration < options_.retimeIterations; ++iteration) {
    ik_.setJointRateLimits(unbounded);
    std::fill(peak.begin(), peak.end(), 0.0);
    const auto n = static_cast<std::size_t>(std::ceil((endTime_ - gait_.time()) / delta));
    rollOut(n, nullptr,
            [&](std::size_t, const gait::GaitSample&, const StepSchedule& schedule,
                const Eigen::VectorXd&, const Eigen::VectorXd& v) {
              if (schedule.nextStep == 0) return;
              const std::size_t step = schedule.nextStep - 1;
              for (int j = 0; j < nj; ++j) {
                if (!std::isfinite(limits(j))) continue;
                peak[step] = std::max(peak[step], std::abs(v(6 + j)) / limits(j));
              }
            });
    bool changed = false;
    for (std::size_t k = firstStep; k < plan_.steps.size(); ++k) {
      SwingTrajectory& step = plan_.steps[k];
      if (peak[k] <= options_.retimeTarget) continue;
      const double longest = std::max(options_.maxSingleSupport, step.singleSupportDuration);
      const double stretched = std::min(
          longest, step.singleSupportDuration * std::min(1.5, peak[k] / options_.retimeTarget));
      if (stretched <= step.singleSupportDuration + 1e-3) continue;
      step.singleSupportDuration = stretched;
      if (options_.smoothSwing) {
        step.singleSupportDuration = retimedClearanceProfile(
            step, map, foot_, options_.swingMargins, options_.swingLimits, longest, profiles_[k]);
      }
      changed = true;
    }
    if (!changed) break;
    // The gait generator anew for the retimed plan.
    rebuildGait();
    endTime_ = gait_.restTime() + gait_.params().settleDuration + options_.extraTime;
  }
  ik_.setJointRateLimits(options_.jointRateFraction * limits);
}

void WalkLoop::planZmpCompensation(double horizon) {
  // Roll the whole-body motion out on the controller's model, from the loop's present state, as
  // the controller would execute it, predict its multi-body ZMP and shift the CoM reference by
  // the bounded solution that cancels the error to IS-MPC's ZMP (zmp_compensation.hpp); repeat
  // on the residual.
  const double delta = gait_.params().delta;
  const double end = horizon > 0.0 ? std::min(endTime_, gait_.time() + horizon) : endTime_;
  const auto n = static_cast<std::size_t>(std::max(0.0, std::ceil((end - gait_.time()) / delta)));
  comShift_.assign(n, Vec2::Zero());
  comShiftRate_.assign(n, Vec2::Zero());
  comHeightShift_.assign(n, 0.0);
  comHeightShiftRate_.assign(n, 0.0);
  comShiftStart_ = gait_.time();
  if (n < 3) {
    comShift_.clear();
    comShiftRate_.clear();
    comHeightShift_.clear();
    comHeightShiftRate_.clear();
    return;
  }
  std::vector<double> sag(n, 0.0);
  std::vector<MotionSample> motion(n);
  std::vector<Vec2> error(n);
  for (int iteration = 0; iteration < options_.compensationIterations; ++iteration) {
    rollOut(n, &comShift_,
            [&](std::size_t k, const gait::GaitSample& g, const StepSchedule&,
                const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
              momentum_.compute(q, v);
              motion[k].com = momentum_.com();
              motion[k].angularMomentum = momentum_.angularMomentum();
              motion[k].zmpReference = g.zmp;
              sag[k] = std::min(0.0, motion[k].com.z() - g.com.z());
            });
    const std::vector<Vec2> zmp = multibodyZmp(motion, delta, kinematics_.totalMass());
    // Each error is clamped to kMaxZmpError: the roll-out's velocities jump where a joint locks
    // at a limit or a foot switches task, and the differences then give one-sample spikes of
    // metres (a servo-driven robot smooths them; passed through the filter they would shift
    // the CoM by decimetres).
    constexpr double kMaxZmpError = 0.15;  // [m], beyond the sole's half-length
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 e = zmp[k] - motion[k].zmpReference.head<2>();
      error[k] = e.cwiseMax(-kMaxZmpError).cwiseMin(kMaxZmpError);
    }
    const std::vector<Vec2> shift = zmpCancellingComShift(error, delta, eta_);
    for (std::size_t k = 0; k < n; ++k) comShift_[k] += shift[k];
  }
  // The CoM height schedule: the last roll-out's sag, eroded (minimum over +-w samples) and then
  // averaged over +-w samples: every average is over eroded values each below the sag at its
  // centre, so the schedule never lies above the sag, and it starts descending w samples early.
  if (options_.comHeightScheduleWindow > 0.0) {
    const auto w = static_cast<std::size_t>(std::lround(options_.comHeightScheduleWindow / delta));
    std::vector<double> eroded(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      double lowest = 0.0;
      for (std::size_t i = k > w ? k - w : 0; i <= std::min(n - 1, k + w); ++i)
        lowest = std::min(lowest, sag[i]);
      eroded[k] = lowest;
    }
    for (std::size_t k = 0; k < n; ++k) {
      double sum = 0.0;
      for (long i = static_cast<long>(k) - static_cast<long>(w); i <= static_cast<long>(k + w);
           ++i) {
        // Outside the roll-out the sag is zero (the motion before it, or after the end, at rest).
        if (i >= 0 && i < static_cast<long>(n)) sum += eroded[static_cast<std::size_t>(i)];
      }
      comHeightShift_[k] = sum / static_cast<double>(2 * w + 1);
    }
  }
  // The shifts' rates (central differences); after replacePlan the shifts fade out over the last
  // second of the horizon (a later replacePlan plans the next span).
  if (horizon > 0.0) {
    for (std::size_t k = 0; k < n; ++k) {
      const double remaining = static_cast<double>(n - 1 - k) * delta;
      comShift_[k] *= std::clamp(remaining / 1.0, 0.0, 1.0);
      comHeightShift_[k] *= std::clamp(remaining / 1.0, 0.0, 1.0);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
    comShiftRate_[k] = (comShift_[b] - comShift_[a]) / (static_cast<double>(b - a) * delta);
    comHeightShiftRate_[k] =
        (comHeightShift_[b] - comHeightShift_[a]) / (static_cast<double>(b - a) * delta);
  }
}

void WalkLoop::dampFeet(const gait::GaitSample& g, bool singleSupport, Foot swingFoot) {
  // Foot damping (control/foot_damping.hpp): for each loaded foot, the measured ground moment
  // about the sole centre against the moment of the reference CoP, the point of the sole
  // (shrunk by copMargin) nearest to the ZMP reference p_z.
  const double hx = std::max(0.0, 0.5 * foot_.length - options_.copMargin);
  const double hy = std::max(0.0, 0.5 * foot_.width - options_.copMargin);
  for (std::size_t i = 0; i < 2; ++i) {
    const Mat3& r = soles_[i].rotation;
    const Vec3& f = wrenches_[i].force;
    const Vec3& m = wrenches_[i].moment;
    const bool swing = singleSupport && swingFoot == (i == 0 ? Foot::Left : Foot::Right);
    const bool loaded = !swing && f.z() > kLoadedForce;
    Vec2 reference = Vec2::Zero();
    if (loaded) {
      // Edge-only: the reference is the measured CoP itself brought inside the shrunk sole, so
      // the ankle yields only to the part of the moment that would roll the foot over an edge.
      const Vec2 measured(-m.y() / f.z(), m.x() / f.z());
      const Vec3 p = options_.copReferenceFromZmp
                         ? Vec3(r.transpose() * (g.zmp - soles_[i].position))
                         : Vec3(measured.x(), measured.y(), 0.0);
      const Vec2 cop(std::clamp(p.x(), -hx, hx), std::clamp(p.y(), -hy, hy));
      reference = control::FootDamping::referenceMoment(cop, f.z());
    }
    const int foot = static_cast<int>(i);
    if (loaded) {
      footDamping_.updateLoaded(foot, m.head<2>(), reference, controlDt_);
    } else {
      // Roll and pitch of the sole (R = Rz(yaw) Ry(pitch) Rx(roll)).
      const Vec2 tilt(std::atan2(r(2, 1), r(2, 2)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)));
      footDamping_.updateFree(foot, tilt, controlDt_);
    }
    offsetAnkle(i, footDamping_.offset(foot), footDamping_.rate(foot));
  }
}

void WalkLoop::offsetAnkle(std::size_t foot, const Vec2& offset, const Vec2& rate) {
  qServo_(ankleRoll_[foot]) += offset.x();
  qdServo_(ankleRoll_[foot]) += rate.x();
  qServo_(anklePitch_[foot]) += offset.y();
  qdServo_(anklePitch_[foot]) += rate.y();
}

void WalkLoop::stabilize(const gait::GaitSample& g, double tau, bool singleSupport,
                         Foot swingFoot) {
  // The stabiliser on the measured foot wrenches (sole frames) and the estimated CoM against
  // IS-MPC's references; its ankle offsets go to the ankle servos after the IK (as foot damping's
  // do), its height offsets to the support soles' targets of the next control step.
  control::StabilizerInput& in = stabilizerIn_;
  in.dt = controlDt_;
  in.omega = eta_;
  in.mass = kinematics_.totalMass();
  in.comReference = comReferenceAt(g, tau);
  in.comReferenceVelocity = comReferenceVelocityAt(g, tau);
  in.comReferenceAcceleration = g.comAcc;
  in.zmpReference = g.zmp;
  in.com = estimate_.com;
  in.comVelocity = estimate_.comVelocity;
  for (std::size_t i = 0; i < 2; ++i) {
    control::StabilizerFootInput& f = i == 0 ? in.left : in.right;
    f.position = soles_[i].position;
    f.rotation = soles_[i].rotation;
    f.force = wrenches_[i].force;
    f.moment = wrenches_[i].moment;
    f.inContact = !(singleSupport && swingFoot == (i == 0 ? Foot::Left : Foot::Right));
    f.halfLength = 0.5 * foot_.length;
    f.halfWidth = 0.5 * foot_.width;
  }
  const control::StabilizerOutput& out = stabilizer_.update(in);
  for (std::size_t i = 0; i < 2; ++i) {
    const control::StabilizerFootOutput& f = i == 0 ? out.left : out.right;
    offsetAnkle(i, f.ankleOffset, f.ankleRate);
  }
}

void WalkLoop::checkContacts() {
  lastContacts_ = sim_.contacts();
  const sim::ContactReport& c = lastContacts_;
  outcome_.maxFrictionRatio = std::max(outcome_.maxFrictionRatio, c.frictionRatio);
  outcome_.maxFootFrictionRatio = std::max(outcome_.maxFootFrictionRatio, c.footFrictionRatio);
  stepFriction_ = std::max(stepFriction_, c.frictionRatio);
  stepFootFriction_ = std::max(stepFootFriction_, c.footFrictionRatio);
  stepRiserForce_ = std::max(stepRiserForce_, c.riserForce);
  outcome_.maxRiserForce = std::max(outcome_.maxRiserForce, c.riserForce);
  if (c.riserForce > 0.0) outcome_.riserContactTime += options_.physicsStep;
  const double soleLow = std::min(sitePosition(sim_, control::Frame::LeftSole).z(),
                                  sitePosition(sim_, control::Frame::RightSole).z());
  const char* reason = nullptr;
  if (c.nonFootContact) {
    reason = "a part other than the feet touched the world";
  } else if (sim_.baseHeight() - soleLow < options_.minBaseHeight) {
    reason = "the waist dropped too low above the feet";
  } else if (sim_.baseHeight() < bottom_) {
    reason = "the robot fell into a hole";
  }
  if (reason != nullptr) {
    outcome_.fell = true;
    outcome_.fallReason = reason;
    if (c.nonFootContact) outcome_.fallReason += " (" + sim_.geomName(c.nonFootGeom) + ")";
    outcome_.fallTime = time();
  }
}

void WalkLoop::applyPushes() {
  // The pushes acting during the coming physics step, summed, at the waist's centre of mass.
  const double t = time();
  Vec3 force = Vec3::Zero();
  for (const Push& p : options_.pushes) {
    if (t >= p.start - 1e-9 && t < p.start + p.duration - 1e-9) force += p.force;
  }
  sim_.setBaseWrench(force);
}

void WalkLoop::adjustStep() {
  if (!schedule_.swinging) return;
  const gait::StepAdjustmentSettings& s = options_.stepAdjustmentSettings;
  const double t = gait_.time();
  const double remaining = schedule_.touchdownTime() - t;
  if (remaining <= 0.0 || gait_.landingInProgress() == nullptr) return;
  // The robot's DCM against IS-MPC's, as the DCM feedback measures it (controlStep).
  const gait::LipState& lip = gait_.state();
  const Vec2 com = estimate_.com.head<2>(), vel = estimate_.comVelocity.head<2>();
  const Vec2 error = (com + vel / eta_) - (lip.com.head<2>() + lip.comVel.head<2>() / eta_);
  // The part of it the support foot's ankle cannot take: beyond the CoP's reach from the sole's
  // centre (the sole shrunk by copMargin), axis by axis in the support sole's frame.
  const Footstep& planned = schedule_.swing.to;
  const Footstep& support = schedule_.anchor[1 - StepSchedule::side(planned.foot)];
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(support.theta).toRotationMatrix();
  const Vec2 local = turn.transpose() * error;
  const Vec2 reach(s.ankleShare * std::max(0.0, 0.5 * foot_.length - options_.copMargin),
                   s.ankleShare * std::max(0.0, 0.5 * foot_.width - options_.copMargin));
  Vec2 beyond = Vec2::Zero();
  for (int a = 0; a < 2; ++a)
    beyond(a) = std::copysign(std::max(0.0, std::abs(local(a)) - reach(a)), local(a));
  if (beyond.norm() < s.trigger) return;
  const Vec2 excess = turn * beyond;
  const std::size_t j = schedule_.nextStep;  // the step after the one in progress
  if (remaining < s.minRemaining) {
    delayTouchdown(excess, support, remaining);
    return;
  }
  // The dwell of the ZMP on the moved footstep: the double support in, the next single support.
  const double dwell =
      schedule_.swing.doubleSupportDuration +
      (j < plan_.steps.size() ? plan_.steps[j].singleSupportDuration : gait_.params().initialShift);
  const Vec2 current = schedule_.shiftTo;
  const auto feasible = [&](const Vec2& d) {
    if (!gait::landingInReach(planned, d, support, s)) return false;
    const std::optional<double> z =
        footholds_->footstepHeight(planned.position.head<2>() + d, planned.theta);
    return z.has_value() && std::abs(*z - planned.position.z()) < 0.01;
  };
  // Timing adaptation: the longest time left to the touch-down (the planned one, then shorter in
  // timingStep down to minSwingLeft) for which a feasible landing takes the whole excess; the
  // shortest if none does.
  double tau = remaining;
  Vec2 desired = current, chosen = current;
  double residual = 1e300;
  // The swing's own time left, run at most maxSpeedUp faster (and no faster than it runs now).
  const double ownLeft = schedule_.swing.singleSupportDuration - schedule_.swingTime(t);
  const double shortest = std::min(remaining, std::max(s.minSwingLeft, ownLeft / s.maxSpeedUp));
  for (double candidate = remaining;; candidate = std::max(shortest, candidate - s.timingStep)) {
    const Vec2 want = current + gait::landingShiftForDcmError(excess, candidate, dwell, eta_);
    const Vec2 got = gait::feasibleLandingShift(gait::clampToReach(planned, want, support, s),
                                                current, feasible, s);
    // A sooner touch-down only where it takes more of the error with a landing that moves.
    if ((got - want).norm() < residual - 1e-4 &&
        (candidate == remaining || got.norm() >= s.minUpdate)) {
      residual = (got - want).norm();
      tau = candidate;
      desired = want;
      chosen = got;
    }
    if (!s.adaptTiming || residual < s.captureTolerance || candidate <= shortest + 1e-9) break;
  }
  const bool sooner = tau < remaining - 1e-9;
  // Where no landing takes any of it, the wait is decided later, once less than minRemaining is
  // left (deciding it now gave 454.5 N s over the push sweep against 459.0: docs/simulation.md).
  if ((chosen - current).norm() < s.minUpdate && !sooner) return;
  if (sooner) {
    const double earlier = remaining - tau;
    gait_.advanceTouchdown(t + tau);
    schedule_.advanceTouchdown(t, t + tau);
    if (j >= 1) plan_.steps[j - 1].singleSupportDuration -= earlier;
    endTime_ -= earlier;
    fadeComShift(t);
    ++outcome_.stepAdjustment.advancedTouchdowns;
    outcome_.stepAdjustment.maxTimingAdvance =
        std::max(outcome_.stepAdjustment.maxTimingAdvance, earlier);
  }
  shiftLandingTo(chosen, t);
  // IS-MPC's loop closed on the measured state for the part of the DCM error the landing takes:
  // the prediction model's DCM moves by it (through its CoM velocity; the position stays, so the
  // CoM reference does not jump); the rest stays the DCM feedback's and the ankle's.
  // A landing held back by its reach or its patch takes only its share of the error.
  const double taken = (chosen - current).norm() / std::max(1e-9, (desired - current).norm());
  gait_.resetCom(lip.com.head<2>(), lip.comVel.head<2>() + eta_ * taken * excess);
  // What the landing could not take (towards the support foot's outer side, where no step of
  // the swing foot widens the support), the support foot takes by carrying the ZMP for longer.
  if (!sooner && taken < 1.0) delayTouchdown((1.0 - taken) * excess, support, remaining);
  ++outcome_.stepAdjustment.landingAdjustments;
  if (adjustedStep_ != j) ++outcome_.stepAdjustment.adjustedSteps;
  adjustedStep_ = j;
  outcome_.stepAdjustment.maxLandingShift =
      std::max(outcome_.stepAdjustment.maxLandingShift, chosen.norm());
}

void WalkLoop::shiftLandingTo(const Vec2& shift, double t) {
  schedule_.shiftLanding(t, shift,
                         std::max(t, schedule_.touchdownTime() - options_.landingShiftLead));
  Vec3 landing = schedule_.swing.to.position;
  landing.head<2>() += shift;
  gait_.moveLanding(landing);
  // The plan follows (the next step lifts off from the measured landing anyway).
  const std::size_t j = schedule_.nextStep;  // the step after the one in progress
  if (j >= 1 && j + 1 < plan_.footsteps.size()) {
    plan_.footsteps[j + 1].position = landing;
    plan_.steps[j - 1].to.position = landing;
    // Step j + 1 lifts off from the landing f^(j+2) (step j from the support foot f^(j+1)).
    if (j + 1 < plan_.steps.size()) plan_.steps[j + 1].from.position = landing;
  }
}

bool WalkLoop::moveLanding(const Vec2& delta) {
  if (!schedule_.swinging || gait_.landingInProgress() == nullptr) return false;
  const double t = gait_.time();
  if (schedule_.touchdownTime() - t < kMinLandingMoveTime) return false;
  shiftLandingTo(schedule_.shiftTo + delta, t);
  ++outcome_.landingRepairs;
  outcome_.maxLandingRepair = std::max(outcome_.maxLandingRepair, delta.norm());
  return true;
}

double WalkLoop::logSpan() const {
  // Every step's touch-down may be put off by up to maxDelay (step adjustment).
  const double delays = options_.stepAdjustment ? options_.stepAdjustmentSettings.maxDelay *
                                                      static_cast<double>(plan_.steps.size())
                                                : 0.0;
  return endTime_ + delays;
}

void WalkLoop::fadeComShift(double t) {
  // The multi-body compensation was planned on the old timing: it fades out over 0.2 s.
  const long k0 = comShiftIndex(t);
  for (long k = std::max(0L, k0); k < static_cast<long>(comShift_.size()); ++k) {
    const double fade = std::clamp(1.0 - static_cast<double>(k - k0) / 20.0, 0.0, 1.0);
    comShift_[static_cast<std::size_t>(k)] *= fade;
    comShiftRate_[static_cast<std::size_t>(k)] *= fade;
    if (static_cast<std::size_t>(k) < comHeightShift_.size()) {
      comHeightShift_[static_cast<std::size_t>(k)] *= fade;
      comHeightShiftRate_[static_cast<std::size_t>(k)] *= fade;
    }
  }
}

void WalkLoop::delayTouchdown(const Vec2& excess, const Footstep& support, double remaining) {
  const gait::StepAdjustmentSettings& s = options_.stepAdjustmentSettings;
  const std::size_t j = schedule_.nextStep;
  if (!(s.maxDelay > 0.0) || excess.norm() < s.trigger) return;
  if (delayedStep_ != j) stepDelay_ = 0.0;
  const double room = s.maxDelay - stepDelay_;  // what this step's touch-down may still be put off
  // The box (and the ZMP with it) rests on the support foot for D more instead of moving on to
  // the landing. With c the support foot and P_T the box plan's capture point at the planned
  // touch-down T (Eq. 15 from T on), the tail of the stability constraint (Eqs. 14-15) at t
  // changes by (1 - e^{-eta D}) e^{-eta (T - t)} (c - P_T): the DCM error IS-MPC's plan can take
  // by waiting, the landing's rule (gait/step_adjustment.hpp) with the ZMP displaced by c - P_T.
  const double T = schedule_.touchdownTime();
  const Vec2 w = support.position.head<2>() - gait_.boxCapturePoint(T).head<2>();
  const double wn = w.norm();
  if (wn < 1e-6) return;
  const double along = excess.dot(w / wn);
  if (along < s.trigger) return;  // not away from the landing: waiting would not help
  const double need = along * std::exp(eta_ * remaining) / wn;
  const double D = need >= 1.0 ? room : std::min(room, -std::log(1.0 - need) / eta_);
  if (D < 0.01) return;
  const double t = gait_.time();
  if (!gait_.delayTouchdown(T + D)) return;
  schedule_.delayTouchdown(t, T + D);
  if (j >= 1) plan_.steps[j - 1].singleSupportDuration += D;
  endTime_ += D;
  fadeComShift(t);
  if (delayedStep_ != j) ++outcome_.stepAdjustment.delayedTouchdowns;
  delayedStep_ = j;
  stepDelay_ += D;
  // IS-MPC's loop closed on the measured state for the part of the error the wait takes: the
  // prediction model's DCM moves by the tail's change, so the plan stays as feasible as it was.
  const Vec2 taken = (1.0 - std::exp(-eta_ * D)) * std::exp(-eta_ * remaining) * w;
  const gait::LipState& lip = gait_.state();
  gait_.resetCom(lip.com.head<2>(), lip.comVel.head<2>() + eta_ * taken);
  outcome_.stepAdjustment.maxTimingDelay =
      std::max(outcome_.stepAdjustment.maxTimingDelay, stepDelay_);
}

void WalkLoop::recordQuality() {
  WalkQualitySample q;
  q.dt = options_.physicsStep;
  const bool swinging = schedule_.swinging;
  const std::size_t swing = StepSchedule::side(schedule_.swing.from.foot);
  for (std::size_t i = 0; i < 2; ++i) {
    q.plannedSupport[i] = !(swinging && i == swing);
    q.footForceZ[i] = lastContacts_.footForce[i].z();
    q.supportNormal[i] = lastContacts_.supportNormal[i];
    q.solePosition[i] = sitePosition(sim_, soleFrameOf(i));
  }
  q.frictionRatio = lastContacts_.frictionMeasured ? lastContacts_.frictionRatio : -1.0;
  q.riserForce = lastContacts_.riserForce;
  q.joints = sim_.layout().jointCount;
  q.appliedTorque = sim_.motorTorques().data();
  q.torqueLimit = sim_.torqueLimits().data();
  q.jointSpeed = sim_.jointSpeeds().data();
  q.speedLimit = sim_.speedLimits().data();
  quality_.add(q);
  stepTorqueRatio_ = std::max(stepTorqueRatio_, quality_.lastTorqueRatio());
  stepSpeedRatio_ = std::max(stepSpeedRatio_, quality_.lastSpeedRatio());
}

void WalkLoop::relocalize(const Vec3& headPosition, const Eigen::Matrix3d& headRotation) {
  if (options_.groundTruthState || !headPosition.allFinite() || !headRotation.allFinite()) return;
  // estimatorKinematics_ holds the estimate of the last sense(), the state the fix is of. The
  // sole is placed from the localized head by the joint kinematics alone (an error of the
  // estimated base attitude, which moves the estimated head, does not count as drift).
  const std::size_t i =
      wrenches_[0].normalForce() >= wrenches_[1].normalForce() ? std::size_t{0} : std::size_t{1};
  if (!contactDetector_.contacts()[i]) return;
  const control::Pose head = estimatorKinematics_.framePose(control::Frame::Head);
  const control::Pose sole = estimatorKinematics_.framePose(soleFrameOf(i));
  const Vec3 localized =
      headPosition + headRotation * (head.rotation.transpose() * (sole.position - head.position));
  drift_ = (localized - sole.position).head<2>();
  // The sole's yaw the same way: the localized head turned by the joints' head-to-sole rotation.
  yawDrift_ = angleDiff(yawOf(Mat3(headRotation * head.rotation.transpose() * sole.rotation)),
                        yawOf(sole.rotation));
  driftPivot_ = sole.position;
  driftMeasured_ = true;
}

Footstep WalkLoop::recordTouchdown(Foot foot) {
  // Where the controller knows the sole to be (estimated, or the simulator's with ground truth).
  const SoleView& s = soles_[StepSchedule::side(foot)];
  Footstep landed;
  landed.foot = foot;
  landed.position = s.position;
  landed.theta = yawOf(s.rotation);
  if (outcome_.landings.size() < outcome_.landings.capacity()) outcome_.landings.push_back(landed);
  Footstep real;
  real.foot = foot;
  real.position = sitePosition(sim_, soleFrameOf(StepSchedule::side(foot)));
  real.theta = yawOf(soleRotation(sim_, soleFrameOf(StepSchedule::side(foot))));
  if (outcome_.trueLandings.size() < outcome_.trueLandings.capacity())
    outcome_.trueLandings.push_back(real);
  ++outcome_.stepsTaken;
  return landed;
}

}  // namespace wos::pipeline
