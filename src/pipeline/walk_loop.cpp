#include "wos/pipeline/walk_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "wos/pipeline/zmp_compensation.hpp"
#include "wos/sim/scene.hpp"
#include "wos/sim/standing.hpp"

namespace wos::pipeline {

namespace {

using Mat3 = Eigen::Matrix3d;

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

double siteYaw(const sim::Simulation& sim, control::Frame f) {
  const Mat3 r = sim.frameRotation(f);
  return std::atan2(r(1, 0), r(0, 0));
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

}  // namespace

WalkLoop::WalkLoop(const Scenario& scenario, const std::string& robotXml, const FootstepPlan& plan,
                   const WalkLoopOptions& options, const gait::GaitParams& gaitParams)
    : WalkLoop(scenario, buildElevationMap(scenario), robotXml, plan, options, gaitParams) {}

WalkLoop::WalkLoop(const Scenario& scenario, const ElevationMap& map, const std::string& robotXml,
                   const FootstepPlan& plan, const WalkLoopOptions& options,
                   const gait::GaitParams& gaitParams)
    : plan_(prepareSteps(plan, map, scenario.foot, options, profiles_)),
      options_(options),
      sim_(scenario, robotXml, simulationOptions(options, scenario)),
      kinematics_(sim_.controllerModel(), sim_.layout()),
      estimator_(sim_),
      gravity_(sim_.controllerModel(), sim_.layout()),
      ik_(kinematics_, sim::nominalPosture(kinematics_), options.ik),
      gait_(plan_, gaitParams),
      footDamping_(options.footDampingSettings),
      stabilizer_(options.stabilizerSettings),
      foot_(scenario.foot),
      momentum_(sim_.controllerModel(), sim_.layout()),
      quality_(sim_.weight(), sim_.layout().jointNames, options.quality) {
  controlDt_ = options.physicsStep * options.physicsStepsPerControl;
  eta_ = gaitParams.eta;
  if (std::abs(controlDt_ * options.controlStepsPerMpc - gaitParams.delta) > 1e-9) {
    throw std::invalid_argument("walk loop: control step x steps per MPC must equal delta");
  }
  if (plan.footsteps.size() < 2) throw std::invalid_argument("walk loop: plan has no stance");
  Stance stance{plan.footsteps[0], plan.footsteps[1]};
  const sim::StandingResult standing =
      sim::standingConfiguration(kinematics_, stance, gait_.state().com);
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
  for (int i = 0; i < 2; ++i) {
    const std::string side = i == 0 ? "L_" : "R_";
    ankleRoll_[static_cast<std::size_t>(i)] = kinematics_.jointIndex(side + "ANKLE_R");
    anklePitch_[static_cast<std::size_t>(i)] = kinematics_.jointIndex(side + "ANKLE_P");
    if (ankleRoll_[static_cast<std::size_t>(i)] < 0 || anklePitch_[static_cast<std::size_t>(i)] < 0)
      throw std::runtime_error("walk loop: robot model lacks the ankle joints");
  }
  // The kinematic controller keeps every joint within a fraction of its speed limit, leaving the
  // servos the rest for their tracking error.
  ik_.setJointRateLimits(options.jointRateFraction * sim_.speedLimits());
  estimator_.estimate(estimate_);
  schedule_ = StepSchedule::atStance(plan, gait_.firstStepTime());
  bottom_ = sim::sceneBottom(scenario);
  endTime_ = gait_.restTime() + gaitParams.settleDuration + options.extraTime;
  if (options.retimeIterations > 0) {
    retimeForJointSpeeds(map, 0, [this] {
      gait_ = gait::GaitGenerator(plan_, gait_.params());
      schedule_ = StepSchedule::atStance(plan_, gait_.firstStepTime());
    });
  }
  log_.reserve(static_cast<std::size_t>(endTime_ / gaitParams.delta) + 16);
  outcome_.landings.reserve(plan.footsteps.size() + 4);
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

  WalkLogRow row;
  row.t = g.t;
  row.comRef = comRef;
  row.com = estimate_.com;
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
  row.singleSupport = g.singleSupport ? 1 : 0;
  row.qpIterations = g.qpIterations;
  row.qpSolveTime = g.qpSolveTime;
  for (std::size_t i = 0; i < 2; ++i) {
    const Mat3 r =
        soleRotation(sim_, i == 0 ? control::Frame::LeftSole : control::Frame::RightSole);
    row.soleTilt[i] = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
    const Vec3 f = r.transpose() * c.footForce[i], m = r.transpose() * c.footMoment[i];
    if (f.z() > kLoadedForce) row.cop[i] = Vec2(-m.y() / f.z(), m.x() / f.z());
    row.ankleOffset[i] =
        options_.stabilizer
            ? (i == 0 ? stabilizer_.output().left : stabilizer_.output().right).ankleOffset
            : footDamping_.offset(static_cast<int>(i));
  }
  row.torqueSaturations = static_cast<int>(sim_.torqueSaturations() - saturationsBefore_);
  row.maxTorqueRatio = stepTorqueRatio_;
  row.maxSpeedRatio = stepSpeedRatio_;
  saturationsBefore_ = sim_.torqueSaturations();
  if (log_.size() < log_.capacity()) log_.push_back(row);
  outcome_.simTime = time();
  return true;
}

void WalkLoop::controlStep(const gait::GaitSample& g, double tau) {
  const double t = g.t + tau;
  estimator_.estimate(estimate_);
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
    const long k = std::lround((g.t - comShiftStart_) / gait_.params().delta);
    if (k >= 0 && k < static_cast<long>(comShift_.size())) {
      const auto i = static_cast<std::size_t>(k);
      ref_.comPosition.head<2>() += comShift_[i] + comShiftRate_[i] * tau;
    }
  }
  advanceStep(t);
  const bool singleSupport = schedule_.swinging;
  const Foot swingFoot = schedule_.swing.from.foot;
  // The swing foot follows the plan's trajectory phi^j, re-based to lift off from where the foot
  // actually stands and to land on the planned footstep f^(j+2); a foot on the ground holds the
  // pose it was measured at when it touched down.
  if (const control::FootReference* s = schedule_.footReferences(t, ref_)) {
    swingRef_ = s->position;
    // Swing-foot feedback: the servos' tracking error of the measured sole, which the
    // controller's model does not see, shifts the model's swing-foot target.
    if (options_.swingFeedbackGain > 0.0) {
      control::FootReference& f = schedule_.swing.from.foot == Foot::Left ? ref_.left : ref_.right;
      f.position += swingFeedback(schedule_.swing.from.foot, f.position);
    }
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
  const Vec3 error = reference - sitePosition(sim_, control::soleFrame(foot));
  Vec3 shift = options_.swingFeedbackGain * error;
  const double norm = shift.norm();
  if (norm > options_.swingFeedbackLimit) shift *= options_.swingFeedbackLimit / norm;
  return shift;
}

void WalkLoop::advanceStep(double t) {
  // Touch-down (end of single support): the landed foot is re-anchored to its measured pose.
  // Lift-off: the next step's trajectory starts from the measured footstep.
  schedule_.advance(t, plan_, profiles_, gait_.firstStepTime(), timeShift_,
                    [this](const SwingTrajectory& step) { return measuredLanding(step); });
}

Footstep WalkLoop::measuredLanding(const SwingTrajectory& step) {
  Footstep a = recordTouchdown(step.from.foot);
  a.position.z() = step.to.position.z();  // the patch's height: the sole is flat on it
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
  const std::size_t rows = static_cast<std::size_t>(endTime_ / gait_.params().delta) + 16;
  if (log_.capacity() < rows) log_.reserve(2 * rows);
  if (outcome_.landings.capacity() < plan_.footsteps.size() + 4)
    outcome_.landings.reserve(2 * plan_.footsteps.size() + 4);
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
  comShiftStart_ = gait_.time();
  if (n < 3) {
    comShift_.clear();
    comShiftRate_.clear();
    return;
  }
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
  // The shift's rate (central differences); after replacePlan the shift fades out over the last
  // second of the horizon (a later replacePlan plans the next span).
  if (horizon > 0.0) {
    for (std::size_t k = 0; k < n; ++k) {
      const double remaining = static_cast<double>(n - 1 - k) * delta;
      comShift_[k] *= std::clamp(remaining / 1.0, 0.0, 1.0);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
    comShiftRate_[k] = (comShift_[b] - comShift_[a]) / (static_cast<double>(b - a) * delta);
  }
}

void WalkLoop::dampFeet(const gait::GaitSample& g, bool singleSupport, Foot swingFoot) {
  // Foot damping (control/foot_damping.hpp): for each loaded foot, the measured ground moment
  // about the sole centre against the moment of the reference CoP, the point of the sole
  // (shrunk by copMargin) nearest to the ZMP reference p_z.
  const double hx = std::max(0.0, 0.5 * foot_.length - options_.copMargin);
  const double hy = std::max(0.0, 0.5 * foot_.width - options_.copMargin);
  for (std::size_t i = 0; i < 2; ++i) {
    const control::Frame frame = i == 0 ? control::Frame::LeftSole : control::Frame::RightSole;
    const Mat3 r = soleRotation(sim_, frame);
    const Vec3 f = r.transpose() * lastContacts_.footForce[i];
    const Vec3 m = r.transpose() * lastContacts_.footMoment[i];
    const bool swing = singleSupport && swingFoot == (i == 0 ? Foot::Left : Foot::Right);
    const bool loaded = !swing && f.z() > kLoadedForce;
    Vec2 reference = Vec2::Zero();
    if (loaded) {
      // Edge-only: the reference is the measured CoP itself brought inside the shrunk sole, so
      // the ankle yields only to the part of the moment that would roll the foot over an edge.
      const Vec2 measured(-m.y() / f.z(), m.x() / f.z());
      const Vec3 p = options_.copReferenceFromZmp
                         ? Vec3(r.transpose() * (g.zmp - sitePosition(sim_, frame)))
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
    const control::Frame frame = i == 0 ? control::Frame::LeftSole : control::Frame::RightSole;
    const Mat3 r = soleRotation(sim_, frame);
    f.position = sitePosition(sim_, frame);
    f.rotation = r;
    f.force = r.transpose() * lastContacts_.footForce[i];
    f.moment = r.transpose() * lastContacts_.footMoment[i];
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

void WalkLoop::recordQuality() {
  WalkQualitySample q;
  q.dt = options_.physicsStep;
  const bool swinging = schedule_.swinging;
  const std::size_t swing = StepSchedule::side(schedule_.swing.from.foot);
  for (std::size_t i = 0; i < 2; ++i) {
    q.plannedSupport[i] = !(swinging && i == swing);
    q.footForceZ[i] = lastContacts_.footForce[i].z();
    q.supportNormal[i] = lastContacts_.supportNormal[i];
    q.solePosition[i] =
        sitePosition(sim_, i == 0 ? control::Frame::LeftSole : control::Frame::RightSole);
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

Footstep WalkLoop::recordTouchdown(Foot foot) {
  const control::Frame f = control::soleFrame(foot);
  Footstep landed;
  landed.foot = foot;
  landed.position = sitePosition(sim_, f);
  landed.theta = siteYaw(sim_, f);
  if (outcome_.landings.size() < outcome_.landings.capacity()) outcome_.landings.push_back(landed);
  ++outcome_.stepsTaken;
  return landed;
}

}  // namespace wos::pipeline
