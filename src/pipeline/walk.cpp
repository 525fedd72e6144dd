#include "wos/pipeline/walk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "wos/core/error.hpp"
#include "wos/pipeline/walk_log.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/offscreen_renderer.hpp"
#include "wos/viz/chart.hpp"
#include "wos/viz/figure.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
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
  s.landingAdjustments = o.landingAdjustments;
  s.adjustedSteps = o.adjustedSteps;
  s.maxLandingShift = o.maxLandingShift;
  s.advancedTouchdowns = o.advancedTouchdowns;
  s.maxTimingAdvance = o.maxTimingAdvance;
  s.maxLandingError = 0.0;
  for (std::size_t i = 0; i < o.landings.size() && i + 2 < plan.footsteps.size(); ++i) {
    s.maxLandingError = std::max(s.maxLandingError,
                                 (o.landings[i].position - plan.footsteps[i + 2].position).norm());
  }
  s.reachedGoal = touchdownInGoal(o.landings, goal);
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

nlohmann::json footstepJson(const Footstep& f) {
  return {{"foot", std::string(toString(f.foot))},
          {"x", f.position.x()},
          {"y", f.position.y()},
          {"z", f.position.z()},
          {"theta", f.theta}};
}

/// Pipes raw RGB frames into ffmpeg, which encodes an H.264 MP4.
class VideoWriter {
 public:
  VideoWriter(const std::string& path, int width, int height, double fps) {
    const std::string cmd = fmt::format(
        "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - -c:v libx264 "
        "-pix_fmt yuv420p -crf 23 '{}'",
        width, height, fps, path);
    pipe_ = popen(cmd.c_str(), "w");
  }
  ~VideoWriter() {
    if (pipe_ != nullptr) pclose(pipe_);
  }
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  bool ok() const { return pipe_ != nullptr; }
  void write(const std::vector<std::uint8_t>& rgb) {
    if (pipe_ != nullptr) std::fwrite(rgb.data(), 1, rgb.size(), pipe_);
  }
  /// Closes the pipe; true if ffmpeg exited with status 0.
  bool close() {
    if (pipe_ == nullptr) return false;
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    return status == 0;
  }

 private:
  std::FILE* pipe_ = nullptr;
};

sim::CameraView followView(const WalkLoop& loop) {
  sim::CameraView v;
  v.lookAt = loop.simulation().basePosition() - Vec3(0.0, 0.0, 0.1);
  v.distance = 3.2;
  v.azimuth = 120.0;
  v.elevation = -22.0;
  return v;
}

void drawWalkPicture(const Scenario& s, const FootstepPlan& plan, const WalkLoop& loop,
                     const std::string& path) {
  // Top: the world from above with the planned and landed footsteps, the CoM and the ZMP.
  const ElevationMap map = buildElevationMap(s);
  viz::MapPainter p = viz::paintScenario(s, map);
  viz::FootStyle planned;
  planned.fillAlpha = 0.25;
  p.drawFootsteps(plan.footsteps, s.foot, false, planned);
  viz::FootStyle landed;
  landed.fillAlpha = 0.8;
  p.drawFootsteps(loop.outcome().landings, s.foot, false, landed);
  std::vector<Vec2> comRef, com;
  std::vector<double> t, zmpRefX, zmpRefY, zmpX, zmpY, left, right;
  for (const WalkLogRow& r : loop.log()) {
    comRef.push_back(r.comRef.head<2>());
    com.push_back(r.com.head<2>());
    t.push_back(r.t);
    zmpRefX.push_back(r.zmpRef.x());
    zmpRefY.push_back(r.zmpRef.y());
    zmpX.push_back(r.zmpMeasured.x());
    zmpY.push_back(r.zmpMeasured.y());
    left.push_back(r.leftForce);
    right.push_back(r.rightForce);
  }
  p.drawPolyline(comRef, viz::palette::kInk, 1.0);
  p.drawPolyline(com, viz::palette::kGoal, 1.5);
  p.setTitle(s.name + ": walked in MuJoCo");
  p.setSubtitle(
      "pale: planned footsteps; solid: measured touch-downs; black: CoM reference; "
      "magenta: CoM estimate");
  // Below: the measured ZMP (the loaded soles' centres of pressure from the contact forces)
  // against IS-MPC's ZMP reference, and the vertical ground reaction of each foot.
  viz::ChartOptions o;
  o.width = std::max(p.width(), 720);
  o.panelHeight = 150;
  viz::TimeSeriesChart chart(o);
  viz::Panel& x = chart.addPanel("ZMP x [m]");
  x.addSeries("ZMP reference", t, zmpRefX, viz::LineStyle::dashed(viz::palette::kInk));
  x.addSeries("measured ZMP (CoP)", t, zmpX, viz::LineStyle::solid(viz::palette::kGoal, 1.2));
  viz::Panel& y = chart.addPanel("ZMP y [m]");
  y.addSeries("ZMP reference", t, zmpRefY, viz::LineStyle::dashed(viz::palette::kInk));
  y.addSeries("measured ZMP (CoP)", t, zmpY, viz::LineStyle::solid(viz::palette::kGoal, 1.2));
  viz::Panel& f = chart.addPanel("vertical force [N]");
  f.addSeries("left foot", t, left, viz::LineStyle::solid(viz::palette::kLeftFoot, 1.2));
  f.addSeries("right foot", t, right, viz::LineStyle::solid(viz::palette::kRightFoot, 1.2));
  const double weight = loop.simulation().weight();
  f.addLevel(weight, "weight", viz::LineStyle::dashed(viz::palette::kInk, 1.0));
  f.addLevel(1.8 * weight, "1.8 x weight (limit)",
             viz::LineStyle::dashed(viz::palette::kObstacle, 1.0));
  chart.setCaption(
      "log.csv every 10 ms (forces are samples: WalkQuality's peaks are per physics step)");
  viz::Figure fig(viz::Figure::Layout::Column);
  fig.add(std::move(p));
  fig.add(std::move(chart));
  fig.save(path);
}

}  // namespace

void fillSummary(const WalkLoop& loop, const FootstepPlan& plan, const GoalRegion& goal,
                 WalkSummary& s) {
  fillFromOutcome(loop, plan, goal, s);
}

void writeWalkPicture(const Scenario& s, const FootstepPlan& plan, const WalkLoop& loop,
                      const std::string& path) {
  drawWalkPicture(s, plan, loop, path);
}

void writeFootstepsJson(const std::string& path, const std::vector<Footstep>& planned,
                        const std::vector<Footstep>& landed) {
  nlohmann::json steps;
  steps["planned"] = nlohmann::json::array();
  for (const Footstep& f : planned) steps["planned"].push_back(footstepJson(f));
  steps["landed"] = nlohmann::json::array();
  for (const Footstep& f : landed) steps["landed"].push_back(footstepJson(f));
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot write the file");
  out << steps.dump(2) << "\n";
}

struct WalkRecorder::Impl {
  std::filesystem::path dir;
  int snapshots = 0;
  double snapshotPeriod = 1.0;
  int snapshotIndex = 0;
  int framePeriod = 1;
  long mpcSteps = 0;
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  std::unique_ptr<VideoWriter> video;
  std::vector<std::uint8_t> rgb;
};

WalkRecorder::WalkRecorder(const WalkLoop& loop, const std::string& directory, int snapshots,
                           double snapshotPeriod, bool video, double videoFps)
    : impl_(std::make_unique<Impl>()) {
  impl_->dir = directory;
  impl_->snapshots = snapshots;
  impl_->snapshotPeriod = snapshotPeriod > 0.0 ? snapshotPeriod : 1.0;
  if (snapshots > 0 || video) {
    try {
      impl_->renderer = std::make_unique<sim::OffscreenRenderer>(loop.simulation().model());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wos walk: no offscreen rendering (%s)\n", e.what());
    }
  }
  if (impl_->renderer && video) {
    impl_->video =
        std::make_unique<VideoWriter>((impl_->dir / "walk.mp4").string(), impl_->renderer->width(),
                                      impl_->renderer->height(), videoFps);
  }
  const double delta = loop.gaitGenerator().params().delta;
  impl_->framePeriod = std::max(1, static_cast<int>(std::lround(1.0 / (videoFps * delta))));
}

WalkRecorder::~WalkRecorder() = default;

void WalkRecorder::afterMpcStep(const WalkLoop& loop) {
  Impl& r = *impl_;
  ++r.mpcSteps;
  if (!r.renderer) return;
  const bool frame = r.video && r.mpcSteps % r.framePeriod == 0;
  const bool snapshot =
      r.snapshotIndex < r.snapshots && loop.time() >= (r.snapshotIndex + 0.5) * r.snapshotPeriod;
  if (!frame && !snapshot) return;
  r.renderer->render(loop.simulation().data(), followView(loop), r.rgb);
  if (frame) r.video->write(r.rgb);
  if (snapshot) {
    sim::writePng((r.dir / fmt::format("snapshot_{}.png", ++r.snapshotIndex)).string(), r.rgb,
                  r.renderer->width(), r.renderer->height());
  }
}

bool WalkRecorder::finish(const WalkLoop& loop) {
  Impl& r = *impl_;
  bool ok = true;
  if (r.video) {
    ok = r.video->close();
    if (!ok) std::fprintf(stderr, "wos walk: ffmpeg failed\n");
    r.video.reset();
  }
  if (r.renderer && loop.outcome().fell) {
    r.renderer->render(loop.simulation().data(), followView(loop), r.rgb);
    sim::writePng((r.dir / "fall.png").string(), r.rgb, r.renderer->width(), r.renderer->height());
  }
  return ok;
}

bool touchdownInGoal(const std::vector<Footstep>& landings, const GoalRegion& goal) {
  for (const Footstep& f : landings) {
    if (goal.contains(f.xy())) return true;
  }
  return false;
}

WalkSummary walkPlan(const Scenario& scenario, const std::string& robotXml,
                     const FootstepPlan& plan, const WalkLoopOptions& options,
                     std::vector<WalkLogRow>* log) {
  WalkSummary s;
  s.planned = true;
  WalkLoop loop(scenario, robotXml, plan, options);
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
  j["scenario"] = r.scenarioPath;
  j["criterion"] = r.criterion;
  j["budget_s"] = r.budget;
  j["max_budget_s"] = r.maxBudget;
  j["planner_params"] = r.plannerParams;
  j["seed"] = r.seed;
  j["plan"] = r.planPath;
  j["body_radius_m"] = r.bodyRadius;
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
  j["qp_failures"] = s.qpFailures;
  j["touchdowns"] = {{"early", s.earlyTouchdowns},
                     {"late", s.lateTouchdowns},
                     {"max_advance_s", s.maxTouchdownAdvance},
                     {"max_delay_s", s.maxTouchdownDelay},
                     {"contact_switch", r.loop.contactSwitch}};
  j["step_adjustment"] = {{"enabled", r.loop.stepAdjustment},
                          {"trigger_m", r.loop.stepAdjustmentSettings.trigger},
                          {"moves", s.landingAdjustments},
                          {"steps_adjusted", s.adjustedSteps},
                          {"max_shift_m", s.maxLandingShift},
                          {"timing", r.loop.stepAdjustmentSettings.adaptTiming},
                          {"touchdowns_advanced", s.advancedTouchdowns},
                          {"max_advance_s", s.maxTimingAdvance}};
  j["quality"] = qualityJson(s.quality);
  j["friction"] = s.friction;
  j["physics_step_s"] = r.loop.physicsStep;
  j["control_step_s"] = r.loop.physicsStep * r.loop.physicsStepsPerControl;
  j["state"] = r.loop.groundTruthState ? "ground truth" : "estimated";
  j["sensor_seed"] = r.loop.sensors.seed;
  j["stabilizer"] = r.loop.stabilizer;
  return j.dump(2) + "\n";
}

WalkSummary runWalk(const WalkRequest& request) {
  namespace fs = std::filesystem;
  const Scenario scenario = loadScenario(request.scenarioPath);
  const std::string robotXml =
      sim::readTextFile(request.robotPath.empty() ? sim::defaultRobotPath() : request.robotPath);
  fs::create_directories(request.runDirectory);
  const fs::path dir(request.runDirectory);
  const auto writeText = [&](const std::string& name, const std::string& text) {
    std::ofstream out(dir / name);
    if (!out) throw InputError((dir / name).string(), "", "cannot write the file");
    out << text;
  };

  // 1. Footstep planning (Sec. 3.2).
  WalkSummary summary;
  std::optional<FootstepPlan> plan;
  if (!request.planPath.empty()) {
    std::ifstream in(request.planPath);
    if (!in) throw InputError(request.planPath, "", "cannot read the plan");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw InputError(request.planPath, "", std::string("not JSON: ") + e.what());
    }
    plan = planning::planFromJson(j, request.planPath);
    if (plan->stepCount() == 0) throw InputError(request.planPath, "steps", "the plan is empty");
  } else {
    planning::PlannerParameters params = planning::makeParameters(
        planning::parseCriterion(request.criterion), request.plannerParams, {});
    if (request.bodyRadius > 0.0) params.rB = request.bodyRadius;
    if (request.footprintMargin >= 0.0) params.footprintMargin = request.footprintMargin;
    params.validate("--body-radius/--footprint-margin");
    planning::FootstepPlanner planner(params, request.seed);
    const planning::PlanningProblem problem = planning::PlanningProblem::fromScenario(scenario);
    if (planner.setup(problem) == planning::PlannerStatus::ExactSolution ||
        planner.statistics().treeSize > 0) {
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
      writeText("summary.json", summaryJson(summary, request));
      return summary;
    }
  }
  summary.planned = true;

  // 2-3. Gait generation and closed-loop simulation (Sec. 3.3-3.5).
  WalkLoop loop(scenario, robotXml, *plan, request.loop, request.gait);
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  if (request.snapshots > 0 || request.video) {
    try {
      renderer = std::make_unique<sim::OffscreenRenderer>(loop.simulation().model());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wos walk: no offscreen rendering (%s)\n", e.what());
    }
  }
  std::unique_ptr<VideoWriter> video;
  if (renderer && request.video) {
    video = std::make_unique<VideoWriter>((dir / "walk.mp4").string(), renderer->width(),
                                          renderer->height(), request.videoFps);
  }
  std::vector<std::uint8_t> rgb;
  const double delta = loop.gaitGenerator().params().delta;
  const int framePeriod =
      std::max(1, static_cast<int>(std::lround(1.0 / (request.videoFps * delta))));
  const double snapshotPeriod =
      request.snapshots > 0 ? loop.endTime() / request.snapshots : loop.endTime() + 1.0;
  int snapshotIndex = 0;
  long mpcSteps = 0;
  Clock::duration loopTime{};
  while (true) {
    const Clock::time_point t0 = Clock::now();
    const bool more = loop.stepMpc();
    loopTime += Clock::now() - t0;
    if (!more) break;
    ++mpcSteps;
    if (!renderer) continue;
    const bool frame = video && mpcSteps % framePeriod == 0;
    const bool snapshot = request.snapshots > 0 && snapshotIndex < request.snapshots &&
                          loop.time() >= (snapshotIndex + 0.5) * snapshotPeriod;
    if (!frame && !snapshot) continue;
    renderer->render(loop.simulation().data(), followView(loop), rgb);
    if (frame) video->write(rgb);
    if (snapshot) {
      sim::writePng((dir / fmt::format("snapshot_{}.png", ++snapshotIndex)).string(), rgb,
                    renderer->width(), renderer->height());
    }
  }
  if (video && !video->close()) std::fprintf(stderr, "wos walk: ffmpeg failed\n");
  if (renderer && loop.outcome().fell) {  // the moment of the fall, for the record
    renderer->render(loop.simulation().data(), followView(loop), rgb);
    sim::writePng((dir / "fall.png").string(), rgb, renderer->width(), renderer->height());
  }

  summary.wallTime = seconds(loopTime);
  fillFromOutcome(loop, *plan, scenario.goal, summary);
  summary.realTimeFactor = summary.wallTime > 0.0 ? summary.simTime / summary.wallTime : 0.0;

  // 4. Outputs.
  writeText("summary.json", summaryJson(summary, request));
  writeLogCsv((dir / "log.csv").string(), loop.log());
  nlohmann::json steps;
  steps["planned"] = nlohmann::json::array();
  for (const Footstep& f : plan->footsteps) steps["planned"].push_back(footstepJson(f));
  steps["landed"] = nlohmann::json::array();
  for (const Footstep& f : loop.outcome().landings) steps["landed"].push_back(footstepJson(f));
  writeText("footsteps.json", steps.dump(2) + "\n");
  drawWalkPicture(scenario, *plan, loop, (dir / "walk.png").string());
  return summary;
}

}  // namespace wos::pipeline
