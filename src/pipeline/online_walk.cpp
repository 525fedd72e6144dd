#include "wos/pipeline/online_walk.hpp"

#include "wos/core/output_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "wos/core/error.hpp"
#include "wos/pipeline/walk_log.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::size_t knownCells(const ElevationMap& m) {
  std::size_t n = 0;
  const Eigen::MatrixXf& e = m.elevationLayer();
  for (Eigen::Index i = 0; i < e.size(); ++i)
    if (!std::isnan(e(i))) ++n;
  return n;
}

// The loop options as the on-line walk runs them. Step adjustment checks a moved landing
// against the scenario's map, which the on-line robot does not know (it plans on what its camera
// has seen): off, and with it the swing's support-tilt compensation, which without a moved
// landing to reach measured no better than letting the rolled robot's swing foot touch down
// early (docs/simulation.md, "Step adjustment").
WalkLoopOptions onlineLoopOptions(WalkLoopOptions o) {
  o.stepAdjustment = false;
  o.supportTiltCompensation = 0.0;
  o.localizationRate = 0.0;  // the fixes come from the walk's localization module
  return o;
}

// A plan made only of the stance `s`: the gait comes to rest over it.
FootstepPlan restingPlan(const Stance& s) {
  FootstepPlan p;
  p.footsteps = {s.swing, s.support};
  return p;
}

}  // namespace

OnlineWalk::OnlineWalk(const Scenario& scenario, const sim::Robot& robot, OnlineOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      planner_(options_.planner, options_.sensor, options_.seed),
      noiseRng_(options_.noiseSeed) {
  if (!(options_.cameraRate > 0.0)) throw std::invalid_argument("online walk: camera rate <= 0");
  options_.loop = onlineLoopOptions(options_.loop);
  // The swing's obstacles on the noisy map: not the cells of a footstep's own tread (R1's z-bar).
  if (options_.onlineSwingRules) {
    options_.loop.swingMargins.floorTolerance =
        std::max(options_.loop.swingMargins.floorTolerance, options_.sensor.heightTolerance);
    options_.loop.swingMargins.verticalPhasesFree = true;
  }
  // The initial stance is the "limited exogenous knowledge" of Sec. 4.1: its heights come from
  // the true map, which is used for nothing else.
  const ElevationMap truth = buildElevationMap(scenario_, 0.0);
  const Stance start = initialStance(scenario_, truth);
  loop_ = std::make_unique<WalkLoop>(scenario_, robot, restingPlan(start), options_.loop);
  sensor_ = std::make_unique<sim::DepthSensor>(
      loop_->simulation(), loop_->simulation().profile().camera, options_.imageWidth,
      options_.imageHeight, options_.minRange, options_.maxRange);
  {
    // The optical frame in the head frame (both on the head link: a constant offset).
    Eigen::Matrix3d r;
    Vec3 p;
    sensor_->opticalPose(loop_->simulation(), r, p);
    const Eigen::Matrix3d head = loop_->simulation().frameRotation(control::Frame::Head);
    opticalInHead_.rotation = head.transpose() * r;
    opticalInHead_.position =
        head.transpose() * (p - loop_->simulation().framePosition(control::Frame::Head));
  }
  intrinsics_.width = sensor_->width();
  intrinsics_.height = sensor_->height();
  intrinsics_.fx = sensor_->fx();
  intrinsics_.fy = sensor_->fy();
  intrinsics_.cx = sensor_->cx();
  intrinsics_.cy = sensor_->cy();
  intrinsics_.minRange = sensor_->minRange();
  intrinsics_.maxRange = sensor_->maxRange();
  image_.width = intrinsics_.width;
  image_.height = intrinsics_.height;
  image_.depth.assign(static_cast<std::size_t>(image_.width) * image_.height, 0.0f);
  cloud_.points.reserve(image_.depth.size());
  cloud_.heightVariance.reserve(image_.depth.size());
  if (options_.driftingLocalization) {
    localization_ = std::make_unique<perception::DriftingLocalization>(options_.drift);
  } else {
    localization_ = std::make_unique<perception::GroundTruthLocalization>();
  }
  const sim::Simulation& sim = loop_->simulation();
  double lo = 0, hi = 0;
  if (sim.jointRange(sim.profile().neckYaw, 0.02, lo, hi)) neckYawLimit_ = std::min(-lo, hi);
  if (sim.jointRange(sim.profile().neckPitch, 0.02, lo, hi))
    neckPitchLow_ = lo, neckPitchHigh_ = hi;

  // M_z^0: what the camera sees at the start, and the cells around the initial stance.
  mapper_ = std::make_unique<perception::ElevationMapper>(scenario_.bounds, scenario_.resolution,
                                                          options_.mapper);
  loop_->mutableSimulation().updateMovingObstacles(0.0);
  captureFrame();
  nextFrameTime_ = 1.0 / options_.cameraRate;
  // The robot stands and looks down at the ground ahead for initialLook seconds: the neck pitch
  // goes there along a quintic (at rest at both ends) over initialLookRamp of it, not as a step
  // of its set point (which held NECK_P at its torque limit for 12 ms at the start of each
  // on-line walk).
  const double pitchFrom = neckPitch_,
               lookRamp = std::clamp(options_.initialLookRamp, 0.0, 1.0) * options_.initialLook;
  const auto lookPitch = [&](double t) {
    const double s = lookRamp > 0.0 ? std::clamp(t / lookRamp, 0.0, 1.0) : 1.0;
    return pitchFrom + (neckPitchHigh_ - pitchFrom) * s * s * s * (10.0 + s * (6.0 * s - 15.0));
  };
  neckPitch_ = lookPitch(loop_->time());
  loop_->setNeckSetpoint(neckYaw_, neckPitch_);
  while (loop_->time() < options_.initialLook - 1e-9) {
    neckPitch_ = lookPitch(loop_->time());
    loop_->setNeckSetpoint(neckYaw_, neckPitch_);
    loop_->mutableSimulation().updateMovingObstacles(loop_->time());
    if (!loop_->stepMpc() || loop_->outcome().fell) break;
    if (loop_->time() >= nextFrameTime_ - 1e-9) {
      captureFrame();
      nextFrameTime_ += 1.0 / options_.cameraRate;
    }
  }
  // The exogenous part: the true heights in a disc around the stance. Its radius by default
  // reaches 0.2 m beyond where the camera, now pitched down, first sees the stance's ground (the
  // lowest image row's centre ray): nearer ground is in the camera's blind zone.
  double radius = options_.seedRadius;
  if (radius <= 0.0) {
    const Eigen::Vector3d ray =
        cameraEstimate_.rotation * intrinsics_.ray(intrinsics_.width / 2, intrinsics_.height - 1);
    const double drop = cameraEstimate_.translation.z() - start.midpoint().z();
    double reach = 1.5;  // [m], if the ray does not point down
    if (ray.z() < -1e-6 && drop > 0.0) {
      const Eigen::Vector3d hit = cameraEstimate_.translation + ray * (drop / -ray.z());
      reach = (hit.head<2>() - start.midpoint().head<2>()).norm();
    }
    radius = reach + 0.2;
  }
  report_.seedRadius = radius;
  ElevationMap known(scenario_.bounds, scenario_.resolution);
  known.forEachCellInDisc(start.midpoint().head<2>(), radius, [&](CellIndex c) {
    if (known.contains(c)) known.set(c, truth.at(c));
    return true;
  });
  mapper_->seed(known, options_.seedVariance);
  lastGazeTime_ = loop_->time();
  report_.initialKnownCells = knownCells(mapper_->snapshot());

  // The initial invocation from the initial stance; the robot stands while it plans.
  launch(start, false);
  const planning::PlannerStatus o = waitForJob();
  applyResult(o, std::max(loop_->nextStepStart(), loop_->gaitGenerator().time()) + restartDelay());
}

OnlineWalk::~OnlineWalk() {
  if (job_ && job_->result.valid()) job_->result.wait();
}

// With an iteration budget, the simulated time after a planner launch at which its result is
// used (OnlineWalk::step) [s]: one control step, about what the start check takes in wall time.
constexpr double kDeterministicResultDelay = 0.01;

planning::PlannerTerminationCondition OnlineWalk::budget() const {
  if (options_.iterationsPerStep > 0) return planning::iterationBudget(options_.iterationsPerStep);
  // Delta T^j = T_ss + T_ds (Sec. 4.5), wall time.
  return planning::timeBudget(options_.planner.singleSupportDuration +
                              options_.planner.doubleSupportDuration);
}

void OnlineWalk::captureFrame() {
  const Clock::time_point t0 = Clock::now();
  const sim::Simulation& sim = loop_->simulation();
  sensor_->capture(sim, image_.depth.data());
  if (options_.depthNoise) {
    // Structured-light axial noise, sigma_z(d) = a + b (d - d0)^2
    // (perception::StructuredLightNoise).
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    for (float& d : image_.depth) {
      if (std::isfinite(d))
        d += static_cast<float>(options_.noise.axialSigma(d)) * gauss(noiseRng_);
    }
  }
  perception::CameraPose truth;
  sensor_->opticalPose(sim, truth.rotation, truth.translation);
  cameraEstimate_ = localization_->estimate(truth, sim.time());
  report_.maxLocalizationError =
      std::max(report_.maxLocalizationError,
               (cameraEstimate_.translation - truth.translation).head<2>().norm());
  if (options_.relocalize) {
    // The localized optical frame, carried to the head frame by their fixed offset.
    const Eigen::Matrix3d head = cameraEstimate_.rotation * opticalInHead_.rotation.transpose();
    loop_->relocalize(cameraEstimate_.translation - head * opticalInHead_.position, head);
  }
  perception::depthToPointCloud(image_, intrinsics_, cameraEstimate_, options_.noise, cloud_);
  // The local map is centred 1.5 m ahead of the camera along its horizontal view direction.
  Vec2 ahead = cameraEstimate_.rotation.col(2).head<2>();
  ahead = ahead.norm() > 1e-6 ? Vec2(ahead.normalized()) : Vec2::Zero();
  mapper_->recenter(cameraEstimate_.translation.head<2>() + 1.5 * ahead);
  mapper_->integrate(cloud_);
  const double s = secondsSince(t0);
  ++report_.frames;
  frameSecondsSum_ += s;
  report_.maxFrameSeconds = std::max(report_.maxFrameSeconds, s);
  report_.meanFrameSeconds = frameSecondsSum_ / report_.frames;
}

void OnlineWalk::updateGaze(double dt) {
  if (!options_.gaze || dt <= 0.0) return;
  // Sec. 4.4: the subgoal f^{j+n|j} (last footstep of the current plan) kept at the image centre
  // by the IBVS law; the camera rates (optical frame: x right, y down) become neck rates: a tilt
  // about the optical x axis is minus the neck pitch (about the head's y axis, to the left), a pan
  // about the optical y axis minus the neck yaw (about the head's z axis, up).
  const Vec3 target = loop_->plan().footsteps.back().position;
  const Eigen::Vector3d w =
      perception::gazeAngularVelocity(cameraEstimate_, target, options_.gazeParams);
  neckYaw_ = std::clamp(neckYaw_ - w.y() * dt, -neckYawLimit_, neckYawLimit_);
  neckPitch_ = std::clamp(neckPitch_ - w.x() * dt, neckPitchLow_, neckPitchHigh_);
  loop_->setNeckSetpoint(neckYaw_, neckPitch_);
  ++report_.gazeFrames;
  if (const auto s = perception::imageFeature(cameraEstimate_, target)) {
    const double xMax = intrinsics_.cx / intrinsics_.fx, yMax = intrinsics_.cy / intrinsics_.fy;
    if (std::abs(s->x()) <= xMax && std::abs(s->y()) <= yMax) ++report_.subgoalInView;
  }
}

void OnlineWalk::launch(const Stance& next, bool atStop) {
  auto map = std::make_shared<const ElevationMap>(mapper_->snapshot());  // M_z^j
  Job job;
  job.map = map;
  job.stance = next;
  job.replaceFrom = loop_->stepsBegun();
  job.boundary = loop_->nextStepStart();
  job.row.step = static_cast<int>(loop_->stepsBegun());
  job.row.simTime = loop_->time();
  job.row.knownCells = knownCells(*map);
  job.row.atStop = atStop;
  // The cells of M_z^j that changed since the last invocation's (for replays; not the loop).
  const std::size_t cells =
      static_cast<std::size_t>(map->cellsX()) * static_cast<std::size_t>(map->cellsY());
  if (recordedMap_.size() != cells) recordedMap_.assign(cells, ElevationMap::kUnknown);
  for (int iy = 0; iy < map->cellsY(); ++iy)
    for (int ix = 0; ix < map->cellsX(); ++ix) {
      const std::size_t i = static_cast<std::size_t>(ix) +
                            static_cast<std::size_t>(iy) * static_cast<std::size_t>(map->cellsX());
      const float z = map->at({ix, iy}), before = recordedMap_[i];
      bool same = false;
      if (std::isnan(z) || std::isnan(before))
        same = std::isnan(z) && std::isnan(before);
      else if (std::isinf(z) || std::isinf(before))
        same = z == before;
      else
        same = std::abs(z - before) <= kMapChange;
      if (same) continue;
      recordedMap_[i] = z;
      job.row.mapCells.push_back(static_cast<std::uint32_t>(i));
      job.row.mapHeights.push_back(z);
    }
  const planning::PlannerTerminationCondition ptc = budget();
  job.result = std::async(std::launch::async, [this, next, map, ptc]() {
    return planner_.replan(next, scenario_.goal, map, scenario_.foot, ptc);
  });
  job_ = std::move(job);
}

planning::PlannerStatus OnlineWalk::waitForJob() {
  if (job_->outcome) return *job_->outcome;
  const Clock::time_point t0 = Clock::now();
  const planning::PlannerStatus o = job_->result.get();
  job_->row.waitSeconds = secondsSince(t0);
  job_->row.stats = planner_.statistics();
  job_->row.stats.outcome = o;
  if (planner_.plan()) job_->row.plan = planner_.plan()->footsteps;
  report_.invocations.push_back(job_->row);
  if (options_.progress) {
    const PlannerInvocation& r = report_.invocations.back();
    std::fprintf(stderr,
                 "wos walk --online: t %.2f s, step %d: %s, %llu iterations, tree %zu "
                 "(reused %zu, removed %zu), plan of %zu steps, %zu known cells, %.2f s\n",
                 r.simTime, r.step, planning::toString(o).c_str(),
                 static_cast<unsigned long long>(r.stats.iterations), r.stats.treeSize,
                 r.stats.reusedVertices, r.stats.removedVertices, r.stats.planSteps, r.knownCells,
                 r.stats.planningSeconds);
    if (!r.stats.invalidStart.empty())
      std::fprintf(stderr, "wos walk --online: step %d: %s\n", r.step,
                   r.stats.invalidStart.c_str());
  }
  job_->outcome = o;
  return o;
}

void OnlineWalk::repairLanding() {
  const std::optional<Vec2>& shift = planner_.landingRepair();
  if (!shift || job_->replaceFrom != loop_->stepsBegun() || !loop_->moveLanding(*shift)) return;
  Stance next = job_->stance;
  next.support.position.head<2>() += *shift;
  ++report_.landingRepairs;
  report_.maxLandingRepair = std::max(report_.maxLandingRepair, shift->norm());
  if (options_.progress)
    std::fprintf(stderr,
                 "wos walk --online: t %.2f s, step %d: landing moved by (%.3f, %.3f) m onto "
                 "ground the newest map shows; planning again\n",
                 loop_->time(), static_cast<int>(job_->replaceFrom), shift->x(), shift->y());
  launch(next, false);
}

void OnlineWalk::applyResult(planning::PlannerStatus o, double startTime) {
  Job job = std::move(*job_);
  job_.reset();
  const std::optional<FootstepPlan>& plan = planner_.plan();
  const bool usable = planning::hasPlan(o) && plan.has_value() && plan->footsteps.size() >= 2;
  if (usable) {
    loop_->replacePlan(*plan, startTime, *job.map);  // P^{j+1,*} takes over at t_s^{j+1}
    return;
  }
  // NoPlan / InvalidStart: the robot comes to rest at the end of the step. InvalidStart ends the
  // run there; after NoPlan the planner gets the unlimited budget of a Fig. 17 stop, and the run
  // ends (reason "no_plan") only if that finds nothing either.
  loop_->replacePlan(restingPlan(job.stance), startTime, *job.map);
  if (o == planning::PlannerStatus::InvalidStart && haltReason_.empty()) {
    haltReason_ = planning::toString(o);
  }
}

double OnlineWalk::restartDelay() const {
  // From a stance midpoint the ZMP needs the initial hold before the box slides to the first
  // support foot, as at the start of the off-line walk: with a shorter hold the IS-MPC QP is
  // infeasible (the divergent component cannot be led towards the support foot in time).
  const gait::GaitParams& g = loop_->gaitGenerator().params();
  return g.initialHold + g.initialShift;
}

double OnlineWalk::startTimeFor(const Job& job) const {
  // When the step in progress was the last of the plan the box heads for the stance midpoint;
  // the new plan then begins restartDelay() later (the box holds, then slides to the support).
  const bool lastStep = loop_->plan().stepCount() <= job.replaceFrom;
  return job.boundary + (lastStep ? restartDelay() : 0.0);
}

void OnlineWalk::stopAtSubgoal() {
  // Fig. 17: at rest at the subgoal; the planner is invoked from this stance with an unlimited
  // budget (in chunks of the per-step budget, capped at stopPlanningCap of wall time) until it
  // returns a new subgoal. The simulation waits meanwhile.
  ++report_.stops;
  const Clock::time_point t0 = Clock::now();
  const FootstepPlan& p = loop_->plan();
  const std::size_t k = p.stepCount();
  const Stance here{p.footsteps[k], p.footsteps[k + 1]};
  while (true) {
    launch(here, true);
    const planning::PlannerStatus o = waitForJob();
    const std::optional<FootstepPlan>& plan = planner_.plan();
    const bool subgoal =
        (o == planning::PlannerStatus::ExactSolution || o == planning::PlannerStatus::Frontier) &&
        plan && plan->stepCount() > 0;
    if (subgoal || o == planning::PlannerStatus::InvalidStart) {
      report_.stopPlanningSeconds += secondsSince(t0);
      const double start =
          std::max(loop_->nextStepStart(), loop_->gaitGenerator().time()) + restartDelay();
      applyResult(o, start);
      return;
    }
    job_.reset();
    if (secondsSince(t0) > options_.stopPlanningCap) {
      report_.stopPlanningSeconds += secondsSince(t0);
      haltReason_ = o == planning::PlannerStatus::NoPlan
                        ? planning::toString(o)
                        : fmt::format("no new subgoal within {:.0f} s of planning at a stop",
                                      options_.stopPlanningCap);
      return;
    }
  }
}

void OnlineWalk::finish(const std::string& reason) {
  if (finished_) return;
  if (job_ && job_->result.valid()) job_->result.wait();
  finished_ = true;
  report_.endReason = reason;
  report_.reachedGoal = touchdownInGoal(loop_->outcome().landings, scenario_.goal);
  const ElevationMap m = mapper_->snapshot();
  report_.finalKnownCells = knownCells(m);
  const ElevationMap truth = buildElevationMap(scenario_, loop_->time());
  double sum2 = 0.0;
  std::size_t n = 0, off = 0;
  for (int ix = 1; ix + 1 < m.cellsX(); ++ix) {
    for (int iy = 1; iy + 1 < m.cellsY(); ++iy) {
      const float z = m.at({ix, iy});
      const float t = truth.at({ix, iy});
      if (!ElevationMap::isGround(z) || !ElevationMap::isGround(t)) continue;
      bool flat = true;
      for (int dx = -1; dx <= 1 && flat; ++dx)
        for (int dy = -1; dy <= 1 && flat; ++dy) flat = truth.at({ix + dx, iy + dy}) == t;
      if (!flat) continue;
      const double e = static_cast<double>(z) - static_cast<double>(t);
      sum2 += e * e;
      ++n;
      if (std::abs(e) > 0.02) ++off;
    }
  }
  report_.mapRmsError = n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  report_.mapErrorAbove2cm = n > 0 ? static_cast<double>(off) / static_cast<double>(n) : 0.0;
}

bool OnlineWalk::step() {
  if (finished_) return false;
  WalkLoop& loop = *loop_;
  const gait::GaitGenerator& gait = loop.gaitGenerator();
  const double delta = gait.params().delta;
  // P^{j+1,*} takes over at t_s^{j+1}: before the MPC step that reaches it, wait for the planner
  // (the simulation waits if it runs faster than real time).
  if (job_ && gait.time() + delta > job_->boundary - 1e-9) {
    const double start = startTimeFor(*job_);
    applyResult(waitForJob(), start);
  }
  // At rest at the end of the plan (1 s after its last step: the gait has come to rest).
  const bool atRest = !job_ && !loop.swinging() && loop.stepsBegun() == loop.plan().stepCount() &&
                      gait.time() >= loop.nextStepStart() + 1.0;
  if (atRest) {
    const bool inGoal = scenario_.goal.contains(loop.plan().footsteps.back().xy());
    if (!haltReason_.empty()) {
      finish(haltReason_);
      return false;
    }
    if (!inGoal) {
      stopAtSubgoal();
      if (!haltReason_.empty()) {
        finish(haltReason_);
        return false;
      }
    }
  }
  // A landing the newest map shows off its ground is moved while the step is in progress (the
  // start check's result comes back within milliseconds), not walked onto and stopped at. With a
  // wall-time budget the result is taken as soon as the job is done (real time); with an
  // iteration budget (a deterministic run) at the first control step kDeterministicResultDelay of
  // simulated time after the launch, waiting for the planner if it is not done: when the result
  // is used must not depend on the machine's load, or the same run takes another route on a
  // loaded machine (measured: the on-line Corridor test ended in invalid_start under a parallel
  // test suite and passed alone).
  const bool resultDue =
      job_ && !job_->outcome && !job_->row.atStop &&
      (options_.iterationsPerStep > 0
           ? loop.time() >= job_->row.simTime + kDeterministicResultDelay - 1e-9
           : job_->result.wait_for(std::chrono::seconds(0)) == std::future_status::ready);
  if (resultDue && waitForJob() == planning::PlannerStatus::InvalidStart) repairLanding();
  // A step after which the robot must come to rest (no plan, or a landing not repaired): the
  // rest is applied as soon as that is known, during the step's single support, so that IS-MPC
  // plans the stop from then on (the box rests on the landing, then slides to the stance
  // midpoint: GaitGenerator::replacePlan). Applied only at the boundary, the DCM had been led on
  // to the next step and the QP could not bring it back in time.
  if (job_ && job_->outcome && !job_->row.atStop && loop.swinging() &&
      (*job_->outcome == planning::PlannerStatus::NoPlan ||
       *job_->outcome == planning::PlannerStatus::InvalidStart))
    applyResult(*job_->outcome, startTimeFor(*job_));
  loop.mutableSimulation().updateMovingObstacles(loop.time());
  if (!loop.stepMpc()) {
    finish(loop.outcome().fell                                        ? "fell"
           : touchdownInGoal(loop.outcome().landings, scenario_.goal) ? "goal"
                                                                      : "ended");
    return false;
  }
  if (loop.outcome().fell) {
    finish("fell");
    return false;
  }
  // The camera at cameraRate of simulated time (frames at the MPC step reaching each period).
  if (loop.time() >= nextFrameTime_ - 1e-9) {
    captureFrame();
    updateGaze(loop.time() - lastGazeTime_);
    lastGazeTime_ = loop.time();
    nextFrameTime_ += 1.0 / options_.cameraRate;
  }
  // t_s^j: a step has just begun; plan from the stance it ends in, during the step.
  if (!job_ && loop.stepsBegun() > launchedFor_) {
    launchedFor_ = loop.stepsBegun();
    const FootstepPlan& p = loop.plan();
    const std::size_t k = loop.stepsBegun();
    const Stance next{p.footsteps[k], p.footsteps[k + 1]};
    const bool finalInGoal = k == p.stepCount() && scenario_.goal.contains(next.support.xy());
    if (!finalInGoal && haltReason_.empty()) launch(next, false);
  }
  if (loop.time() > options_.maxSimTime) {
    finish("time_limit");
    return false;
  }
  return true;
}

void OnlineWalk::run(const std::function<void(const OnlineWalk&)>& perMpcStep) {
  while (step()) {
    if (perMpcStep) perMpcStep(*this);
  }
}

std::string plannerCsvHeader() {
  return "j,t,outcome,iterations,tree_size,reused_vertices,removed_vertices,plan_steps,"
         "goal_or_frontier,planning_s,goal_vertices,frontier_vertices,best_cost,known_cells,"
         "at_stop,wait_s,update_s,added,rejected_r1,rejected_r2,rejected_swing,rejected_body,"
         "adjusted";
}

void writeReplansJson(const std::string& path, const ElevationMap& map,
                      const std::vector<PlannerInvocation>& rows) {
  nlohmann::json j;
  j["origin"] = {map.origin().x(), map.origin().y()};
  j["resolution"] = map.resolution();
  j["cells"] = {map.cellsX(), map.cellsY()};
  j["map_change_m"] = OnlineWalk::kMapChange;
  j["invocations"] = nlohmann::json::array();
  for (const PlannerInvocation& r : rows) {
    nlohmann::json inv = {{"t", r.simTime},
                          {"step", r.step},
                          {"outcome", planning::toString(r.stats.outcome)},
                          {"at_stop", r.atStop}};
    if (!r.stats.invalidStart.empty()) inv["invalid_start"] = r.stats.invalidStart;
    nlohmann::json plan = nlohmann::json::array();
    for (const Footstep& f : r.plan)
      plan.push_back(
          {f.position.x(), f.position.y(), f.position.z(), f.theta, std::string(toString(f.foot))});
    inv["plan"] = std::move(plan);
    nlohmann::json cells = nlohmann::json::array(), heights = nlohmann::json::array(),
                   unknown = nlohmann::json::array(), holes = nlohmann::json::array();
    for (std::size_t k = 0; k < r.mapCells.size(); ++k) {
      const float z = r.mapHeights[k];
      if (ElevationMap::isUnknown(z)) {
        unknown.push_back(r.mapCells[k]);
      } else if (std::isinf(z)) {
        holes.push_back(r.mapCells[k]);
      } else {
        cells.push_back(r.mapCells[k]);
        heights.push_back(std::round(static_cast<double>(z) * 1e4) / 1e4);
      }
    }
    inv["map_cells"] = std::move(cells);
    inv["map_heights"] = std::move(heights);
    inv["map_unknown_cells"] = std::move(unknown);
    inv["map_hole_cells"] = std::move(holes);
    j["invocations"].push_back(std::move(inv));
  }
  writeTextFile(path, j.dump() + "\n", "run directory");
}

void writePlannerCsv(const std::string& path, const std::vector<PlannerInvocation>& rows) {
  OutputFile file(path, "run directory");
  std::ostream& out = file.stream();
  out << plannerCsvHeader() << "\n";
  for (const PlannerInvocation& r : rows) {
    const planning::ReplanStatistics& s = r.stats;
    const char* gf = s.outcome == planning::PlannerStatus::ExactSolution ? "goal"
                     : s.outcome == planning::PlannerStatus::Frontier    ? "frontier"
                                                                         : "none";
    out << fmt::format(
        "{},{:.3f},{},{},{},{},{},{},{},{:.4f},{},{},{:.3f},{},{},{:.4f},{:.4f},{},{},{},{},{},{}"
        "\n",
        r.step, r.simTime, planning::toString(s.outcome), s.iterations, s.treeSize,
        s.reusedVertices, s.removedVertices, s.planSteps, gf, s.planningSeconds, s.goalVertices,
        s.frontierVertices, s.bestCost, r.knownCells, r.atStop ? 1 : 0, r.waitSeconds,
        s.updateSeconds, s.added, s.rejectedR1, s.rejectedR2, s.rejectedSwing, s.rejectedBody,
        s.adjusted);
  }
  file.commit();
}

namespace {

void drawMapPicture(const OnlineWalk& w, const ElevationMap& m, const std::string& path) {
  const Scenario& s = w.scenario();
  viz::MapPainter p(m.bounds());
  p.drawElevation(m);
  p.drawGoal(s.goal);
  viz::FootStyle landed;
  landed.fillAlpha = 0.8;
  p.drawFootsteps(w.loop().outcome().landings, s.foot, false, landed);
  p.setTitle(s.name + ": elevation map built on-line");
  p.setSubtitle(
      fmt::format("{} depth frames; unknown cells as such; executed footsteps", w.report().frames));
  p.save(path);
}

std::string onlineSummaryJson(const WalkSummary& s, const OnlineRequest& r, const OnlineWalk& w) {
  WalkRequest walk = r.walk;
  walk.loop = onlineLoopOptions(walk.loop);  // the loop as OnlineWalk runs it
  nlohmann::json j = nlohmann::json::parse(summaryJson(s, walk));
  const OnlineOptions& o = r.online;
  const OnlineReport& rep = w.report();
  j["online"] = true;
  // The on-line planner's parameters are onlinePlannerDefaults() with --set, never --params.
  j["planner_params"] = o.planner.adjustment.enabled != 0 ? "paper, foothold_adjust=1" : "paper";
  j["localization"] = o.driftingLocalization ? "drift" : "truth";
  j["relocalize"] = o.relocalize;
  j["iterations_per_step"] = o.iterationsPerStep;
  j["budget_s"] = o.iterationsPerStep > 0
                      ? 0.0
                      : o.planner.singleSupportDuration + o.planner.doubleSupportDuration;
  j["end_reason"] = rep.endReason;
  j["plan_ends_in_goal"] = w.scenario().goal.contains(w.loop().plan().footsteps.back().xy());
  j["invocations"] = rep.invocations.size();
  j["replans"] = rep.invocations.empty() ? 0 : rep.invocations.size() - 1;
  std::map<std::string, int> outcomes;
  double planningSum = 0.0, planningMax = 0.0, waitSum = 0.0;
  std::uint64_t iterationSum = 0;
  std::size_t treeMax = 0, reusedSum = 0;
  for (const PlannerInvocation& inv : rep.invocations) {
    ++outcomes[planning::toString(inv.stats.outcome)];
    planningSum += inv.stats.planningSeconds;
    planningMax = std::max(planningMax, inv.stats.planningSeconds);
    waitSum += inv.waitSeconds;
    iterationSum += inv.stats.iterations;
    treeMax = std::max(treeMax, inv.stats.treeSize);
    reusedSum += inv.stats.reusedVertices;
  }
  const double n = rep.invocations.empty() ? 1.0 : static_cast<double>(rep.invocations.size());
  j["outcomes"] = outcomes;
  j["mean_planning_s"] = planningSum / n;
  j["max_planning_s"] = planningMax;
  j["mean_wait_s"] = waitSum / n;
  j["mean_iterations"] = static_cast<double>(iterationSum) / n;
  j["mean_reused_vertices"] = static_cast<double>(reusedSum) / n;
  j["max_tree_size"] = treeMax;
  j["stops"] = rep.stops;
  j["stop_planning_s"] = rep.stopPlanningSeconds;
  j["max_localization_error_m"] = rep.maxLocalizationError;
  j["landing_repairs"] = rep.landingRepairs;
  j["max_landing_repair_m"] = rep.maxLandingRepair;
  j["depth_frames"] = rep.frames;
  j["image_size"] = {o.imageWidth, o.imageHeight};
  j["camera_rate_hz"] = o.cameraRate;
  j["mean_frame_mapping_ms"] = 1e3 * rep.meanFrameSeconds;
  j["max_frame_mapping_ms"] = 1e3 * rep.maxFrameSeconds;
  j["seed_radius_m"] = rep.seedRadius;
  j["initial_known_cells"] = rep.initialKnownCells;
  j["final_known_cells"] = rep.finalKnownCells;
  j["map_rms_error_m"] = rep.mapRmsError;
  j["map_error_above_2cm_fraction"] = rep.mapErrorAbove2cm;
  j["gaze_subgoal_in_view_fraction"] =
      rep.gazeFrames > 0 ? static_cast<double>(rep.subgoalInView) / rep.gazeFrames : 0.0;
  return j.dump(2) + "\n";
}

}  // namespace

planning::PlannerParameters onlinePlannerDefaults() {
  planning::PlannerParameters p;
  // Without it the on-line Corridor's seed 2 stopped on its 0.08 m tread for good (step 127,
  // no catalogue step from that stance passes R1 and B; docs/benchmarks.md, "On-line again").
  p.adjustment.enabled = 1;
  return p;
}

WalkSummary runOnlineWalk(const OnlineRequest& request, OnlineReport* report) {
  Scenario scenario = loadScenario(request.walk.scenarioPath);
  const std::string robotPath =
      request.walk.robotPath.empty() ? sim::defaultRobotPath() : request.walk.robotPath;
  const sim::Robot robot = sim::readRobot(robotPath);
  const WalkRequest wr = forRobot(request.walk, robot, scenario);
  const RunOutputs outputs(wr.runDirectory);
  OnlineOptions options = request.online;
  options.loop = wr.loop;
  options.seed = wr.seed;
  options.planner = withRobotParameters(options.planner, robot);
  options.planner.setCriterion(planning::parseCriterion(wr.criterion));
  applyBodyModel(wr, options.planner);

  std::unique_ptr<OnlineWalk> walk;
  try {
    walk = std::make_unique<OnlineWalk>(scenario, robot, options);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(robotPath, "", std::string("cannot start the on-line walk: ") + e.what());
  }
  WalkRecorder recorder(walk->loop(), outputs.directory(), wr.snapshots, request.snapshotPeriod,
                        wr.video, wr.videoFps);
  Clock::duration loopTime{};
  while (true) {
    const Clock::time_point t0 = Clock::now();
    const bool more = walk->step();
    loopTime += Clock::now() - t0;
    if (!more) break;
    recorder.afterMpcStep(walk->loop());
  }
  recorder.finish(walk->loop());

  const WalkLoop& loop = walk->loop();
  WalkSummary summary;
  summary.robotWarnings = robot.warnings;
  summary.planned = !walk->report().invocations.empty() && loop.plan().stepCount() > 0;
  summary.wallTime = std::chrono::duration<double>(loopTime).count();
  fillSummary(loop, loop.plan(), scenario.goal, summary);
  summary.realTimeFactor = summary.wallTime > 0.0 ? summary.simTime / summary.wallTime : 0.0;
  for (const PlannerInvocation& inv : walk->report().invocations)
    summary.planningTime += inv.stats.planningSeconds;
  if (summary.fallReason.empty() && walk->report().endReason != "goal" &&
      walk->report().endReason != "fell") {
    summary.fallReason = walk->report().endReason;
  }

  outputs.writeText("summary.json", onlineSummaryJson(summary, request, *walk));
  outputs.writeWalk(scenario, loop.plan(), loop);
  const ElevationMap finalMap = walk->map();  // one snapshot for the picture and the file
  drawMapPicture(*walk, finalMap, outputs.path("map.png"));
  saveElevationMap(finalMap, outputs.path("map.json"));
  writePlannerCsv(outputs.path("planner.csv"), walk->report().invocations);
  writeReplansJson(outputs.path("replans.json"), walk->map(), walk->report().invocations);
  if (report != nullptr) *report = walk->report();
  return summary;
}

}  // namespace wos::pipeline
