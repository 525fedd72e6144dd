#pragma once
/// @file walk.hpp
/// `wos walk`: the off-line pipeline end to end (paper Fig. 2): plan the footsteps with the RRT*
/// planner, generate the gait with IS-MPC, walk the plan in MuJoCo, and write the run directory:
/// summary.json, log.csv, plan.json-like footsteps, a top-view plot, offscreen snapshots and an
/// MP4 video (ffmpeg).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/pipeline/run_outputs.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/planning/planner_parameters.hpp"

namespace wos::pipeline {

/// What `wos walk` is asked.
struct WalkRequest {
  std::string scenarioPath;         ///< scenario file (YAML)
  std::string criterion = "steps";  ///< planner criterion: steps | height | clearance
  double budget = 1.0;              ///< planner time budget [s]
  /// Planning goes on past `budget` until a first plan is found, up to this long [s] (<= budget:
  /// stop at the budget, with or without a plan).
  double maxBudget = 60.0;
  /// The planner's parameters: "recommended" (data/planner/recommended.yaml, the extensions
  /// measured to beat the paper's algorithm), "paper" (Sec. 3.2.4), or a YAML file.
  std::string plannerParams = "recommended";
  std::uint64_t iterations = 0;  ///< planner iteration budget (0: none; with it, deterministic)
  std::uint64_t seed = 1;        ///< planner seed
  /// A stored plan.json to walk instead of planning ("" : plan with the RRT* planner). The plan
  /// is checked against the scenario only by the walk itself (docs/simulation.md).
  std::string planPath;
  /// r_b of the planner's body cylinder B for this robot [m]: the paper's 0.25 m does not hold
  /// the HRP-4-like robot's arms (0.21 m either side of the torso) while the waist sways up to
  /// ~0.1 m over the support foot; walking with 0.25 m, the elbows brush the walls of Corridor
  /// and Maze. <= 0: the planner's default.
  double bodyRadius = 0.32;
  /// r_s of the planner's support body disc for this robot [m] (PlannerParameters::rS): in
  /// single support the HRP-4-like robot's torso reaches 0.21 m either side of the waist, and
  /// the waist stands 3-4 cm beyond the CoM, over the support sole (the swing leg's mass
  /// pulls the CoM inwards); 0.25 m covers both. With 0.22 m a fresh Maze plan's torso touched a
  /// wall 0.227 m from the support sole's centre (docs/planner.md, "Feasibility"). <= 0: off.
  double supportBodyRadius = 0.25;
  /// The planner's enlarged footprint (footprint_margin of R1 and R3, paper Sec. 3.2.1: "one
  /// typically uses an enlarged footprint" against positioning errors) for plans that are to be
  /// walked [m]: with the exact footprint the planner puts toes and heels within a cell of a riser,
  /// which the servo-tracked sole then strikes. < 0: the planner's default (0, as in wos plan).
  /// Off-line only: the on-line planner keeps its own (OnlineOptions::planner), the exact
  /// footprint, because its fused map already grows every vertical face by up to a cell and with
  /// 0.01 m the on-line Corridor found no way off its staircase (docs/online.md).
  double footprintMargin = 0.01;
  std::string runDirectory;  ///< where the outputs go
  /// The robot: a profile (.yaml) or a bare MJCF following the hrp4like naming ("" :
  /// data/robots/hrp4like.yaml).
  std::string robotPath;
  /// The robot profile's body model (RobotProfile::bodyRadius, supportBodyRadius) replaces
  /// bodyRadius and supportBodyRadius where it gives one (`wos walk` sets this false when
  /// --body-radius or --support-body-radius is given).
  bool robotBodyModel = true;
  /// Where the robot's sanity warnings go (sim::Robot::warnings), once, before the walk (empty:
  /// only to summary.json's robot_warnings).
  std::function<void(const std::string&)> warn;
  int snapshots = 6;       ///< offscreen snapshots spread over the run (0: none)
  bool video = true;       ///< render an MP4 with ffmpeg
  double videoFps = 25.0;  ///< video frame rate [1/s]
  WalkLoopOptions loop;    ///< loop settings
  gait::GaitParams gait;   ///< gait generator (3D IS-MPC) parameters
};

/// What a walk achieved (the content of summary.json).
struct WalkSummary {
  /// The robot's sanity warnings (sim::Robot::warnings), for summary.json.
  std::vector<std::string> robotWarnings;
  bool planned = false;  ///< the planner returned a plan reaching G
  /// reached_goal, not fell, and the walk good under the strict definition (quality.passed).
  bool success = false;
  bool reachedGoal = false;  ///< a measured touch-down inside the goal region
  bool fell = false;         ///< see WalkOutcome
  std::string fallReason;    ///< see WalkOutcome
  int stepsPlanned = 0;      ///< steps of the plan
  int stepsTaken = 0;        ///< touch-downs with the robot standing
  double simTime = 0.0;      ///< simulated time [s]
  double wallTime = 0.0;     ///< wall time of the closed loop (planning and rendering excluded) [s]
  double realTimeFactor = 0.0;        ///< simTime / wallTime
  double planningTime = 0.0;          ///< [s]
  double maxFrictionRatio = 0.0;      ///< see WalkOutcome (total ground reaction)
  double maxFootFrictionRatio = 0.0;  ///< see WalkOutcome (loaded feet one by one)
  double maxGaitFrictionRatio = 0.0;  ///< see WalkOutcome (the generated trajectory's, Sec. 3.5)
  double maxRiserForce = 0.0;         ///< see WalkOutcome (foot strikes on risers) [N]
  double riserContactTime = 0.0;      ///< see WalkOutcome [s]
  double maxComTrackingError = 0.0;   ///< see WalkOutcome [m]
  double maxLandingError = 0.0;       ///< largest distance touch-down vs planned footstep [m]
  /// The same with the simulator's sole positions: where the feet really landed (the estimate's
  /// drift included) [m].
  double maxTrueLandingError = 0.0;
  int relocalizations = 0;         ///< touch-downs at which a localization fix moved the estimate
  double maxRelocalization = 0.0;  ///< the largest drift such a fix measured [m]
  double maxRelocalizationYaw = 0.0;   ///< the largest yaw error such a fix measured [rad]
  int qpFailures = 0;                  ///< MPC steps without an optimal QP
  int earlyTouchdowns = 0;             ///< steps ended early by a detected contact
  int lateTouchdowns = 0;              ///< steps whose touch-down came after T_ss
  double maxTouchdownAdvance = 0.0;    ///< largest advance of an early touch-down [s]
  double maxTouchdownDelay = 0.0;      ///< largest delay of a late touch-down [s]
  StepAdjustmentStats stepAdjustment;  ///< see WalkOutcome
  WalkQuality quality;                 ///< the strict definition's figures (walk_quality.hpp)
  double friction = 0.0;               ///< the foot-ground friction coefficient simulated [-]
};

/// Whether a footstep list has a measured touch-down in the goal region of the scenario.
bool touchdownInGoal(const std::vector<Footstep>& landings, const GoalRegion& goal);
/// The same, or a landing within `tolerance` [m] of the planned footstep it executes (landings[i]
/// of plan.footsteps[i + 2]) when that footstep is in the goal: a plan whose goal footstep lies
/// 0.5 mm inside the goal's edge is reached by a landing 1 mm off it.
bool touchdownInGoal(const std::vector<Footstep>& landings, const GoalRegion& goal,
                     const FootstepPlan& plan, double tolerance);
/// The landing tolerance of touchdownInGoal for the walks' success [m].
inline constexpr double kGoalLandingTolerance = 0.01;

/// Walks one given plan in one scenario (no planning) and fills the summary; writes nothing.
WalkSummary walkPlan(const Scenario& scenario, const sim::Robot& robot, const FootstepPlan& plan,
                     const WalkLoopOptions& options, std::vector<WalkLogRow>* log = nullptr);

/// The whole pipeline: plan, walk, write RUN_DIR. Throws wos::InputError on bad input.
/// Sets the planner's body model for the walking robot from `request` (docs/planner.md,
/// "Feasibility"): r_b = bodyRadius if > 0 (else `params`' own), r_s = supportBodyRadius (<= 0:
/// off). The off-line and on-line walks, and the campaigns that plan as they do, all use it.
void applyBodyModel(const WalkRequest& request, planning::PlannerParameters& params);

/// `request` and `scenario` for `robot` (as sim::readRobot read it): the scenario's foot becomes
/// the robot's sole (the footprint the planner checks, R1 and R3); the robot's warnings go to
/// WalkRequest::warn; its profile's body model replaces the request's, else the request's radii
/// are scaled by its size (Robot::lengthScale), unless WalkRequest::robotBodyModel is false.
WalkRequest forRobot(WalkRequest request, const sim::Robot& robot, Scenario& scenario);

/// The planner parameters `params` for `robot`: scaled to its size (planning::scaledForRobot
/// with Robot::lengthScale), then its own keys (RobotProfile::plannerYaml) over them; throws
/// InputError naming the profile.
planning::PlannerParameters withRobotParameters(planning::PlannerParameters params,
                                                const sim::Robot& robot);

WalkSummary runWalk(const WalkRequest& request);

/// summary.json's text.
std::string summaryJson(const WalkSummary& s, const WalkRequest& request);

// ---- shared by the off-line and the on-line case (the outputs: run_outputs.hpp) ----
/// Fills the walk fields of `s` (fell, steps, friction, CoM and landing errors, reached_goal,
/// the strict definition's figures, success) from a finished loop and the plan it walked.
void fillSummary(const WalkLoop& loop, const FootstepPlan& plan, const GoalRegion& goal,
                 WalkSummary& s);
}  // namespace wos::pipeline
