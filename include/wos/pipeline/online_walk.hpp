#pragma once
/// @file online_walk.hpp
/// The on-line case end to end (paper Sec. 4, Fig. 14): the off-line closed loop (WalkLoop) plus
/// the head depth camera, localization, elevation mapping (Sec. 4.2), the sensor-based footstep
/// planner (Sec. 4.3, Algorithm 2) run in a worker thread during each step, and visual task
/// generation (Sec. 4.4). At t_s^j the planner gets the snapshot M_z^j and the stance
/// (f_swg^{j+1}, f_sup^{j+1}) the robot will have at t_s^{j+1}; its plan P^{j+1,*} takes over at
/// t_s^{j+1} (WalkLoop::replacePlan). Fallback of Fig. 17: a kept valid part is walked; once the
/// robot reaches the end of its plan outside G it stops and the planner runs until it finds a new
/// subgoal. docs/online.md describes the architecture, threading and timing.

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "wos/perception/depth_camera.hpp"
#include "wos/perception/elevation_mapper.hpp"
#include "wos/perception/gaze.hpp"
#include "wos/perception/localization.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/planning/sensor_based_planner.hpp"
#include "wos/sim/depth_sensor.hpp"

namespace wos::pipeline {

/// The on-line walk's planner parameters by default: the paper's (Sec. 3.2.4) with the
/// continuous foothold adjustment on (foothold_adjust = 1, on the sensed map's R1; docs/online.md).
planning::PlannerParameters onlinePlannerDefaults();

/// Settings of the on-line loop (defaults: the paper's Sec. 4.5 where it gives values).
struct OnlineOptions {
  int imageWidth = 160;                    ///< depth image width [px]
  int imageHeight = 120;                   ///< depth image height [px]
  double cameraRate = 30.0;                ///< depth frames per second of simulated time [1/s]
  double minRange = 0.3;                   ///< closest valid depth [m]
  double maxRange = 4.0;                   ///< farthest valid depth [m]
  bool depthNoise = true;                  ///< add the structured-light noise to every depth image
  perception::StructuredLightNoise noise;  ///< its model (sigma quadratic in depth)
  std::uint64_t noiseSeed = 1;             ///< RNG seed of the depth noise
  bool driftingLocalization = false;       ///< false: ground truth; true: drift + noise
  perception::DriftParams drift;           ///< the drifting localization's parameters
  perception::ElevationMapperParams mapper = defaultMapperParams();  ///< the mapper's tuning
  /// Radius of the disc around the initial stance midpoint whose true heights seed M_z^0 (the
  /// paper's "limited exogenous knowledge about the starting location") [m]; <= 0: 0.2 m beyond
  /// the camera's blind zone (where, the neck pitched down to its limit, the lowest image row
  /// meets the ground: ~1.3 m ahead for the HRP-4-like robot).
  double seedRadius = 0.0;
  double seedVariance = 1e-4;  ///< variance given to the seeded cells [m^2]
  /// Per-invocation budget: 0 gives the wall-time budget T_ss + T_ds (the paper's); N > 0, N
  /// ExpandTree iterations (deterministic runs, tests).
  std::uint64_t iterationsPerStep = 0;
  /// Wall-time cap of the "unlimited" budget at a Fig. 17 stop (the planner is invoked again and
  /// again from the stop stance until it returns a goal or frontier plan) [s].
  double stopPlanningCap = 120.0;
  /// The swing profiles' on-line rules (docs/simulation.md, "Swing"): a footstep's own tread is
  /// the cells within the sensor-based planner's z-bar of it, and the vertical phases have no
  /// obstacles. false: the off-line rules (the on-line walk's until 2026-12-25).
  bool onlineSwingRules = true;
  std::uint64_t seed = 1;  ///< planner RNG seed
  /// The planner's parameters (criterion, catalogue, ...): onlinePlannerDefaults().
  planning::PlannerParameters planner = onlinePlannerDefaults();
  planning::SensorPlannerSettings sensor;  ///< n-bar, z-bar, kappa-bar, k_gamma of Eq. (23)
  bool gaze = true;                        ///< visual task generation (Sec. 4.4)
  /// Every camera frame's localization fix corrects the state estimate's drift at the next
  /// touch-down (WalkLoop::relocalize), so that the plan (made on the map, in the world) is
  /// walked in the world; off: the controller walks it in its own drifting leg-odometry frame.
  bool relocalize = true;
  perception::GazeParams gazeParams;  ///< the IBVS gain and rate bound
  double maxSimTime = 600.0;          ///< the run is abandoned after this [s]
  /// Before the initial invocation the robot stands this long with the neck pitched down
  /// (the camera's view "at its initial pose", Sec. 4.1) [s].
  double initialLook = 1.0;
  /// The neck pitch goes to its downward look along a quintic over this fraction of initialLook
  /// (0: a step of its set point, as before 2026-12-25, which held NECK_P at its torque limit for
  /// 12 ms) [-].
  double initialLookRamp = 0.5;
  bool progress = false;  ///< one line on stderr per planner invocation
  WalkLoopOptions loop;   ///< the closed loop's settings

  /// The mapper's tuning for walking: noise outliers above a cell (up to 5 cm) do not replace it,
  /// and a cell reaches M_z only once its height is known to sigma <= 5 mm (R1's z-bar is 2 cm).
  static perception::ElevationMapperParams defaultMapperParams() {
    perception::ElevationMapperParams p;
    p.minReplaceJump = 0.05;
    p.maxVariance = 2.5e-5;
    return p;
  }
};

/// One planner invocation (a row of planner.csv).
struct PlannerInvocation {
  int step = 0;                      ///< j: steps begun when it was launched (0: initial)
  double simTime = 0.0;              ///< simulated time of the launch, t_s^j [s]
  std::size_t knownCells = 0;        ///< known cells of M_z^j
  bool atStop = false;               ///< part of the unlimited-budget search at a Fig. 17 stop
  double waitSeconds = 0.0;          ///< wall time the simulation waited for it at t_s^{j+1} [s]
  planning::ReplanStatistics stats;  ///< the planner's counters
  std::vector<Footstep> plan;        ///< the footsteps of the plan it returned (empty: none)
  /// The cells of M_z^j that changed since the previous invocation's map (became known, or moved
  /// by more than OnlineWalk::kMapChange): index ix + iy * cellsX, and their heights [m]
  /// (kUnknown / kHole as in ElevationMap). Replaying them in order rebuilds each M_z^j to within
  /// kMapChange (replans.json, `wos view`).
  std::vector<std::uint32_t> mapCells;
  std::vector<float> mapHeights;  ///< the heights of mapCells [m]
};

/// How an on-line run ended and what it measured.
struct OnlineReport {
  bool reachedGoal = false;                    ///< a measured touch-down inside G
  std::string endReason;                       ///< "goal", "fell", "no_plan", "invalid_start", ...
  std::vector<PlannerInvocation> invocations;  ///< every planner invocation, in order
  int stops = 0;  ///< Fig. 17 stops (robot at rest at a subgoal, unlimited budget)
  /// Landings of steps in progress moved because the newest map showed them off their ground
  /// (SensorPlannerSettings::landingRepairReach; the planner was then invoked again).
  int landingRepairs = 0;
  double maxLandingRepair = 0.0;      ///< the largest of those moves [m]
  double stopPlanningSeconds = 0.0;   ///< wall time spent planning at those stops [s]
  int frames = 0;                     ///< depth frames mapped
  double maxFrameSeconds = 0.0;       ///< slowest frame: capture + cloud + mapping [s]
  double meanFrameSeconds = 0.0;      ///< mean of the same [s]
  int gazeFrames = 0;                 ///< frames at which the gaze law ran
  int subgoalInView = 0;              ///< of those, frames with the subgoal inside the image
  double seedRadius = 0.0;            ///< radius of the seeded disc of M_z^0 [m]
  std::size_t initialKnownCells = 0;  ///< known cells of M_z^0
  std::size_t finalKnownCells = 0;    ///< known cells of the final map
  /// Evaluation only (the loop never sees the true map): over the final map's known cells whose
  /// 3 x 3 neighbourhood is flat in the true map, the RMS of (mapped - true height) [m] ...
  double mapRmsError = 0.0;
  double mapErrorAbove2cm = 0.0;  ///< ... and the fraction of them off by more than 2 cm
  /// Evaluation only: the largest horizontal error of the localization's camera position over
  /// the frames [m] (the drift of perception::DriftingLocalization; the maps, the plans and the
  /// relocalized feet are all in its frame, so the feet land off the plans by about this much).
  double maxLocalizationError = 0.0;
};

/// The on-line loop of Fig. 14 over one scenario.
class OnlineWalk {
 public:
  /// Builds the world and the loop with the robot standing in the scenario's initial stance,
  /// seeds the map, captures the first frame and runs the initial invocation (the robot stands
  /// while it plans). Throws std::runtime_error if the stance cannot be reached.
  OnlineWalk(const Scenario& scenario, const sim::Robot& robot, OnlineOptions options = {});
  /// Waits for a pending planner thread.
  ~OnlineWalk();
  /// Not copyable (owns a thread's work).
  OnlineWalk(const OnlineWalk&) = delete;
  /// Not copyable.
  OnlineWalk& operator=(const OnlineWalk&) = delete;

  /// Advances one MPC step (10 ms) with sensing, mapping, gaze and planning; false once over.
  bool step();
  /// Runs to the end; `perMpcStep` (may be empty) is called after every MPC step.
  void run(const std::function<void(const OnlineWalk&)>& perMpcStep = {});

  /// The closed loop (plan(), outcome(), log()).
  const WalkLoop& loop() const { return *loop_; }
  /// What happened so far.
  const OnlineReport& report() const { return report_; }
  /// A snapshot of the current global elevation map M_z.
  ElevationMap map() const { return mapper_->snapshot(); }
  /// The scenario.
  const Scenario& scenario() const { return scenario_; }
  /// The options in use.
  const OnlineOptions& options() const { return options_; }
  /// The camera pose estimate of the last frame (optical frame, p_w = R p_c + t).
  const perception::CameraPose& cameraEstimate() const { return cameraEstimate_; }
  /// True once the run is over.
  bool finished() const { return finished_; }

  /// A map cell's height change that PlannerInvocation::mapCells records [m].
  static constexpr float kMapChange = 0.01f;

 private:
  struct Job {
    std::future<planning::PlannerStatus> result;
    std::shared_ptr<const ElevationMap> map;
    Stance stance;
    std::size_t replaceFrom = 0;                     // stepsBegun() of the loop at launch
    double boundary = 0.0;                           // t_s^{j+1}: when the result takes over [s]
    PlannerInvocation row;                           // the row being filled
    std::optional<planning::PlannerStatus> outcome;  // once waitForJob() has taken the result
  };
  void captureFrame();
  void updateGaze(double dt);
  void launch(const Stance& next, bool atStop);
  planning::PlannerStatus waitForJob();
  // The landing repair: a job that returned InvalidStart during the step, with a repair shift,
  // moves the landing in progress and is launched again from the repaired stance.
  void repairLanding();
  void applyResult(planning::PlannerStatus o, double startTime);
  double startTimeFor(const Job& job) const;
  double restartDelay() const;
  void stopAtSubgoal();
  void finish(const std::string& reason);
  planning::PlannerTerminationCondition budget() const;

  Scenario scenario_;
  OnlineOptions options_;
  std::unique_ptr<WalkLoop> loop_;
  std::unique_ptr<sim::DepthSensor> sensor_;
  std::unique_ptr<perception::Localization> localization_;
  std::unique_ptr<perception::ElevationMapper> mapper_;
  planning::SensorBasedFootstepPlanner planner_;
  perception::CameraIntrinsics intrinsics_;
  perception::DepthImage image_;
  perception::PointCloud cloud_;
  perception::CameraPose cameraEstimate_;
  control::Pose opticalInHead_;  // the camera's optical frame in the head frame (constant)
  std::mt19937_64 noiseRng_;
  std::optional<Job> job_;
  std::vector<float> recordedMap_;  // each cell's height as the invocations' map deltas left it
  OnlineReport report_;
  double nextFrameTime_ = 0.0;
  double frameSecondsSum_ = 0.0;
  double neckYaw_ = 0.0, neckPitch_ = 0.0;                                  // gaze setpoints [rad]
  double neckYawLimit_ = 1.2, neckPitchLow_ = -0.5, neckPitchHigh_ = 0.42;  // [rad]
  double lastGazeTime_ = 0.0;
  std::size_t launchedFor_ = 0;  // stepsBegun() value the last launch was made for
  std::string haltReason_;       // set once the run must end when the robot is at rest
  bool finished_ = false;
};

/// What `wos walk SCENARIO --online` is asked.
struct OnlineRequest {
  /// Scenario, run directory, robot, criterion, seed, body radius, snapshots, video and loop
  /// settings, as off-line (its budget and plan are ignored: the per-step budget is T_ss + T_ds).
  WalkRequest walk;
  OnlineOptions online;          ///< the on-line loop
  double snapshotPeriod = 10.0;  ///< simulated time between offscreen snapshots [s]
};

/// The on-line pipeline end to end: runs OnlineWalk and writes RUN_DIR: summary.json (the
/// off-line fields plus the on-line ones), log.csv, footsteps.json (the executed plan and the
/// touch-downs), walk.png, snapshot_*.png, walk.mp4, map.png (the final M_z with its unknown
/// cells and the executed footsteps) and planner.csv. Throws wos::InputError on bad input.
WalkSummary runOnlineWalk(const OnlineRequest& request, OnlineReport* report = nullptr);

/// planner.csv's header (no newline).
std::string plannerCsvHeader();
/// Writes one row per invocation; throws std::runtime_error if the file cannot be written.
void writePlannerCsv(const std::string& path, const std::vector<PlannerInvocation>& rows);
/// Writes replans.json: the map's grid (origin, resolution, cells), then per invocation its time,
/// step, outcome, the plan it returned ([x, y, z, theta, foot] per footstep) and the cells of
/// its map that changed since the previous one (map_cells with map_heights [m],
/// map_unknown_cells, map_hole_cells; cell index ix + iy * cells[0]). `wos view` replays it.
void writeReplansJson(const std::string& path, const ElevationMap& map,
                      const std::vector<PlannerInvocation>& rows);

}  // namespace wos::pipeline
