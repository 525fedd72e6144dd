#include "wos/pipeline/walk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "wos/core/angles.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The largest distance of the i-th touch-down of `landings` from footstep f^(i+3) of `plan` [m].
double maxLandingError(const std::vector<Footstep>& landings, const FootstepPlan& plan) {
  double worst = 0.0;
  for (std::size_t i = 0; i < landings.size() && i + 2 < plan.footsteps.size(); ++i)
    worst = std::max(worst, (landings[i].position - plan.footsteps[i + 2].position).norm());
  return worst;
}

void fillFromOutcome(const WalkLoop& loop, const FootstepPlan& plan, const GoalRegion& goal,
                     WalkSummary& s) {
  const WalkOutcome& o = loop.outcome();
  s.fell = o.fell;
  s.fallReason = o.fallReason;
  s.stepsPlanned = static_cast<int>(plan.stepCount());
  s.stepsTaken = o.stepsTaken;
  s.simTime = o.simTime;
  s.maxFrictionRatio = o.maxFrictionRatio;
  s.maxFootFrictionRatio = o.maxFootFrictionRatio;
  s.maxGaitFrictionRatio = o.maxGaitFrictionRatio;
  s.maxRiserForce = o.maxRiserForce;
  s.riserContactTime = o.riserContactTime;
  s.maxComTrackingError = o.maxComTrackingError;
  s.qpFailures = o.qpFailures;
  s.earlyTouchdowns = o.earlyTouchdowns;
  s.lateTouchdowns = o.lateTouchdowns;
  s.maxTouchdownAdvance = o.maxTouchdownAdvance;
  s.maxTouchdownDelay = o.maxTouchdownDelay;
  s.stepAdjustment = o.stepAdjustment;
  s.maxLandingError = maxLandingError(o.landings, plan);
  s.maxTrueLandingError = maxLandingError(o.trueLandings, plan);
  s.relocalizations = o.relocalizations;
  s.maxRelocalization = o.maxRelocalization;
  s.maxRelocalizationYaw = o.maxRelocalizationYaw;
  s.reachedGoal = touchdownInGoal(o.landings, goal, plan, kGoalLandingTolerance);
  s.quality = loop.quality();
  s.friction = loop.simulation().contactSettings().friction;
  s.success = s.reachedGoal && !s.fell && s.quality.passed;
}

nlohmann::json qualityJson(const WalkQuality& q) {
  return {{"passed", q.passed},
          {"failures", q.failures},
          {"flights", q.flights},
          {"longest_unloaded_s", q.longestFlight},
          {"stances", q.stances},
          {"median_stance_slip_m", q.medianSlip},
          {"max_stance_slip_m", q.maxSlip},
          {"peak_foot_force_over_weight", q.peakNormalForce},
          {"peak_foot_force_time_s", q.peakNormalForceTime},
          {"friction_ratio_p50", q.frictionP50},
          {"friction_ratio_p99", q.frictionP99},
          {"friction_ratio_max", q.frictionMax},
          {"max_riser_force_n", q.maxRiserForce},
          {"riser_contact_time_s", q.riserTime},
          {"max_torque_over_limit", q.maxTorqueRatio},
          {"max_torque_joint", q.maxTorqueJoint},
          {"torque_saturation_time_s", q.saturationTime},
          {"max_speed_over_limit", q.maxSpeedRatio},
          {"max_speed_joint", q.maxSpeedJoint},
          {"over_speed_time_s", q.overSpeedTime}};
}

}  // namespace

void fillSummary(const WalkLoop& loop, const FootstepPlan& plan, const GoalRegion& goal,
                 WalkSummary& s) {
  fillFromOutcome(loop, plan, goal, s);
}

bool touchdownInGoal(const std::vector<Footstep>& landings, const GoalRegion& goal) {
  for (const Footstep& f : landings) {
    if (goal.contains(f.xy())) return true;
  }
  return false;
}

bool touchdownInGoal(const std::vector<Footstep>& landings, const GoalRegion& goal,
                     const FootstepPlan& plan, double tolerance) {
  if (touchdownInGoal(landings, goal)) return true;
  for (std::size_t i = 0; i < landings.size() && i + 2 < plan.footsteps.size(); ++i) {
    const Footstep& planned = plan.footsteps[i + 2];
    if (goal.contains(planned.xy()) &&
        (landings[i].position - planned.position).head<2>().norm() <= tolerance)
      return true;
  }
  return false;
}

WalkSummary walkPlan(const Scenario& scenario, const sim::Robot& robot, const FootstepPlan& plan,
                     const WalkLoopOptions& options, std::vector<WalkLogRow>* log) {
  WalkSummary s;
  s.planned = true;
  WalkLoop loop(scenario, robot, plan, options);
  const Clock::time_point start = Clock::now();
  loop.run();
  s.wallTime = seconds(Clock::now() - start);
  fillFromOutcome(loop, plan, scenario.goal, s);
  s.realTimeFactor = s.wallTime > 0.0 ? s.simTime / s.wallTime : 0.0;
  if (log != nullptr) *log = loop.log();
  return s;
}

std::string summaryJson(const WalkSummary& s, const WalkRequest& r) {
  nlohmann::json j;
  j["robot_warnings"] = s.robotWarnings;
  j["scenario"] = r.scenarioPath;
  // Absolute paths of the world and the robot, for `wos view` run from anywhere.
  std::error_code ec;
  const std::filesystem::path scenarioFile = std::filesystem::absolute(r.scenarioPath, ec);
  j["scenario_file"] = ec ? r.scenarioPath : scenarioFile.lexically_normal().string();
  const std::string robot = r.robotPath.empty() ? sim::defaultRobotPath() : r.robotPath;
  const std::filesystem::path robotFile = std::filesystem::absolute(robot, ec);
  j["robot"] = ec ? robot : robotFile.lexically_normal().string();
  j["criterion"] = r.criterion;
  j["budget_s"] = r.budget;
  j["max_budget_s"] = r.maxBudget;
  j["planner_params"] = r.plannerParams;
  j["seed"] = r.seed;
  j["plan"] = r.planPath;
  j["body_radius_m"] = r.bodyRadius;
  j["support_body_radius_m"] = r.supportBodyRadius;
  j["footprint_margin_m"] = r.footprintMargin;
  j["planned"] = s.planned;
  j["success"] = s.success;
  j["reached_goal"] = s.reachedGoal;
  j["fell"] = s.fell;
  j["fall_reason"] = s.fallReason;
  j["steps_planned"] = s.stepsPlanned;
  j["steps_taken"] = s.stepsTaken;
  j["sim_time_s"] = s.simTime;
  j["wall_time_s"] = s.wallTime;
  j["real_time_factor"] = s.realTimeFactor;
  j["planning_time_s"] = s.planningTime;
  j["max_friction_ratio"] = s.maxFrictionRatio;
  j["max_foot_friction_ratio"] = s.maxFootFrictionRatio;
  j["max_gait_friction_ratio"] = s.maxGaitFrictionRatio;
  j["max_riser_force_n"] = s.maxRiserForce;
  j["riser_contact_time_s"] = s.riserContactTime;
  j["max_com_tracking_error_m"] = s.maxComTrackingError;
  j["max_landing_error_m"] = s.maxLandingError;
  j["max_true_landing_error_m"] = s.maxTrueLandingError;
  j["relocalizations"] = {{"count", s.relocalizations},
                          {"max_m", s.maxRelocalization},
                          {"max_yaw_rad", s.maxRelocalizationYaw},
                          {"rate_hz", r.loop.localizationRate},
                          {"max_step_m", r.loop.maxRelocalizationStep},
                          {"max_yaw_step_rad", r.loop.maxRelocalizationYawStep}};
  j["qp_failures"] = s.qpFailures;
  j["touchdowns"] = {{"early", s.earlyTouchdowns},
                     {"late", s.lateTouchdowns},
                     {"max_advance_s", s.maxTouchdownAdvance},
                     {"max_delay_s", s.maxTouchdownDelay},
                     {"contact_switch", r.loop.contactSwitch}};
  j["step_adjustment"] = {{"enabled", r.loop.stepAdjustment},
                          {"trigger_m", r.loop.stepAdjustmentSettings.trigger},
                          {"moves", s.stepAdjustment.landingAdjustments},
                          {"steps_adjusted", s.stepAdjustment.adjustedSteps},
                          {"max_shift_m", s.stepAdjustment.maxLandingShift},
                          {"timing", r.loop.stepAdjustmentSettings.adaptTiming},
                          {"touchdowns_advanced", s.stepAdjustment.advancedTouchdowns},
                          {"max_advance_s", s.stepAdjustment.maxTimingAdvance},
                          {"max_delay_setting_s", r.loop.stepAdjustmentSettings.maxDelay},
                          {"touchdowns_delayed", s.stepAdjustment.delayedTouchdowns},
                          {"max_delay_s", s.stepAdjustment.maxTimingDelay},
                          {"support_tilt_compensation", r.loop.supportTiltCompensation}};
  j["quality"] = qualityJson(s.quality);
  j["friction"] = s.friction;
  j["impratio"] = r.loop.contact.impratio;
  j["physics_step_s"] = r.loop.physicsStep;
  j["control_step_s"] = r.loop.physicsStep * r.loop.physicsStepsPerControl;
  j["state"] = r.loop.groundTruthState ? "ground truth" : "estimated";
  j["sensor_seed"] = r.loop.sensors.seed;
  j["stabilizer"] = r.loop.stabilizer;
  const control::StabilizerSettings& st = r.loop.stabilizerSettings;
  j["stabilizer_settings"] = {{"dcm_feedback", st.enableDcmFeedback},
                              {"ankle_roll_admittance", st.ankleRollAdmittance},
                              {"ankle_pitch_admittance", st.anklePitchAdmittance},
                              {"force_difference_admittance", st.forceDifferenceAdmittance},
                              {"com_admittance", st.enableComAdmittance}};
  j["swing_feedback"] = {{"gain", r.loop.swingFeedbackGain},
                         {"tilt_gain", r.loop.swingTiltFeedbackGain},
                         {"limit_m", r.loop.swingFeedbackLimit}};
  return j.dump(2) + "\n";
}

WalkRequest forRobot(WalkRequest request, const sim::Robot& robot, Scenario& scenario) {
  if (robot.sole) scenario.foot = *robot.sole;
  if (request.warn)
    for (const std::string& w : robot.warnings) request.warn(robot.profile.model + ": " + w);
  if (!request.robotBodyModel) return request;
  const RobotProfile& p = robot.profile;
  const double l = robot.lengthScale;
  request.bodyRadius = p.bodyRadius ? *p.bodyRadius : l * request.bodyRadius;
  request.supportBodyRadius =
      p.supportBodyRadius ? *p.supportBodyRadius : l * request.supportBodyRadius;
  return request;
}

planning::PlannerParameters withRobotParameters(planning::PlannerParameters params,
                                                const sim::Robot& robot) {
  params = planning::scaledForRobot(params, robot.lengthScale);
  const RobotProfile& p = robot.profile;
  if (p.plannerYaml.empty()) return params;
  return planning::parsePlannerParameters(p.plannerYaml, p.file + " (planner)", params);
}

void applyBodyModel(const WalkRequest& request, planning::PlannerParameters& params) {
  if (request.bodyRadius > 0.0) params.body.rB = request.bodyRadius;
  params.body.rS = std::max(0.0, request.supportBodyRadius);
}

namespace {

void checkPlanFitsScenario(const FootstepPlan& plan, const Scenario& scenario,
                           const std::string& planPath) {
  // A plan made for another scenario (or another start) would be walked into its walls.
  for (std::size_t i = 0; i < 2; ++i) {
    const Footstep& f = plan.footsteps[i];
    const FootPose& start = f.foot == Foot::Left ? scenario.startLeft : scenario.startRight;
    if ((f.position.head<2>() - start.xy).norm() > 0.01 ||
        std::abs(wrapAngle(f.theta - start.yaw)) > 0.01)
      throw InputError(
          planPath, fmt::format("footsteps[{}]", i),
          fmt::format("not the scenario {}'s start stance: the plan was made for "
                      "another scenario or start",
                      scenario.source),
          fmt::format("({:.3f}, {:.3f}, {:.3f}) against ({:.3f}, {:.3f}, {:.3f})", f.position.x(),
                      f.position.y(), f.theta, start.xy.x(), start.xy.y(), start.yaw));
  }
  for (std::size_t i = 2; i < plan.footsteps.size(); ++i)
    if (!scenario.bounds.contains(plan.footsteps[i].xy()))
      throw InputError(planPath, fmt::format("footsteps[{}]", i),
                       "lies outside the scenario " + scenario.source + "'s map");
}

}  // namespace

WalkSummary runWalk(const WalkRequest& given) {
  Scenario scenario = loadScenario(given.scenarioPath);
  // Checked before the planner's budget is spent.
  const sim::Robot robot = sim::readRobot(given.robotPath);
  const WalkRequest request = forRobot(given, robot, scenario);
  (void)withRobotParameters({}, robot);  // its planner keys are checked, even for a --plan
  const RunOutputs outputs(request.runDirectory);

  // 1. Footstep planning (Sec. 3.2).
  WalkSummary summary;
  summary.robotWarnings = robot.warnings;
  std::optional<FootstepPlan> plan;
  if (!request.planPath.empty()) {
    plan = planning::loadPlanFile(request.planPath);
    if (plan->stepCount() == 0) throw InputError(request.planPath, "steps", "the plan is empty");
    checkPlanFitsScenario(*plan, scenario, request.planPath);
  } else {
    planning::PlannerParameters params =
        withRobotParameters(planning::makeParameters(planning::parseCriterion(request.criterion),
                                                     request.plannerParams, {}),
                            robot);
    applyBodyModel(request, params);
    if (request.footprintMargin >= 0.0) params.footprintMargin = request.footprintMargin;
    params.validate("--body-radius/--support-body-radius/--footprint-margin");
    planning::FootstepPlanner planner(params, request.seed);
    const planning::PlanningProblem problem = planning::PlanningProblem::fromScenario(scenario);
    if (planning::readyToSolve(planner.setup(problem))) {
      // The budget, then on until a first plan (a newcomer's walk should walk), up to maxBudget.
      const planning::PlannerTerminationCondition solved(
          [](const planning::PlannerProgress& p) { return std::isfinite(p.bestCost()); });
      const planning::PlannerTerminationCondition ptc =
          request.iterations > 0
              ? planning::iterationBudget(request.iterations)
              : (planning::timeBudget(request.budget) && solved) ||
                    planning::timeBudget(std::max(request.budget, request.maxBudget));
      planner.solve(ptc);
    }
    summary.planningTime = planner.statistics().planningSeconds;
    plan = planner.bestPlan();
    if (!plan) {
      summary.fallReason = "no plan: " + planner.message();
      outputs.writeText("summary.json", summaryJson(summary, request));
      return summary;
    }
  }
  summary.planned = true;

  // 2-3. Gait generation and closed-loop simulation (Sec. 3.3-3.5).
  WalkLoop loop(scenario, robot, *plan, request.loop, request.gait);
  WalkRecorder recorder(loop, outputs.directory(), request.snapshots,
                        request.snapshots > 0 ? loop.endTime() / request.snapshots : 1.0,
                        request.video, request.videoFps);
  Clock::duration loopTime{};
  while (true) {
    const Clock::time_point t0 = Clock::now();
    const bool more = loop.stepMpc();
    loopTime += Clock::now() - t0;
    if (!more) break;
    recorder.afterMpcStep(loop);
  }
  recorder.finish(loop);

  summary.wallTime = seconds(loopTime);
  fillFromOutcome(loop, *plan, scenario.goal, summary);
  summary.realTimeFactor = summary.wallTime > 0.0 ? summary.simTime / summary.wallTime : 0.0;

  // 4. Outputs.
  outputs.writeText("summary.json", summaryJson(summary, request));
  outputs.writeWalk(scenario, *plan, loop, request.planPath);
  return summary;
}

}  // namespace wos::pipeline
