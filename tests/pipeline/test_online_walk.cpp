// The on-line case end to end (paper Sec. 4, Fig. 14): pipeline::OnlineWalk in MuJoCo with the
// head camera, the elevation mapper and the sensor-based planner. Slow (whole walks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "wos/pipeline/online_walk.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/robot_model.hpp"
#include "wos_test_temp.hpp"

namespace wos::pipeline {
namespace {

// A flat floor of 7 m x 3 m with a low crate beside the straight line and the goal 4.6 m ahead:
// beyond what the head camera sees from the start (~3.8 m), so the first plans end at the
// frontier of the map.
Scenario smallWorld() {
  Scenario s;
  s.name = "small";
  s.resolution = 0.02;
  s.bounds = {Vec2(-0.8, -1.5), Vec2(5.6, 1.5)};
  Patch floor;
  floor.center = Vec2(2.4, 0);
  floor.size = Vec2(6.4, 3.0);
  floor.name = "floor";
  s.patches.push_back(floor);
  Patch crate;
  crate.center = Vec2(2.0, 0.9);
  crate.size = Vec2(0.4, 0.4);
  crate.height = 0.5;
  crate.name = "crate";
  s.patches.push_back(crate);
  s.startLeft = {Vec2(0, 0.1), 0.0};
  s.startRight = {Vec2(0, -0.1), 0.0};
  s.startSwing = Foot::Right;
  s.goal = {Vec2(4.6, 0), 0.5};
  return s;
}

OnlineOptions testOptions() {
  OnlineOptions o;
  // Noise-free depth: with the structured-light noise the walks of docs/benchmarks.md ("On-line
  // walks") stop earlier or never start (Corridor); these tests are about the loop.
  o.depthNoise = false;
  o.iterationsPerStep = 3000;  // deterministic budget per invocation
  o.planner.body.rB = 0.32;    // the body cylinder of `wos walk` for this robot
  o.maxSimTime = 70.0;
  o.stopPlanningCap = 20.0;
  return o;
}

// Every executed footstep (touch-down) lies flat on one patch of the true map, at its height.
void expectValidOnTrueMap(const Scenario& s, const WalkLoop& loop) {
  const ElevationMap truth = buildElevationMap(s);
  const std::vector<Footstep>& planned = loop.plan().footsteps;
  const int taken = loop.outcome().stepsTaken;
  ASSERT_LE(static_cast<std::size_t>(taken) + 2, planned.size());
  for (int i = 0; i < taken + 2; ++i) {
    const Footstep& f = planned[static_cast<std::size_t>(i)];
    const auto z = footprintHeight(truth, footprintOf(f.xy(), f.theta, s.foot), 1e-3);
    ASSERT_TRUE(z.has_value()) << "footstep " << i + 1 << " at (" << f.position.x() << ", "
                               << f.position.y() << ") is not flat on the true map";
    EXPECT_NEAR(*z, f.position.z(), 0.02) << "footstep " << i + 1;
  }
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// A short on-line walk toward a goal beyond the initial map, through `wos walk --online`'s
// pipeline function (run directory included).
TEST(OnlineWalkSlow, WalksToAGoalBeyondTheInitialMap) {
  namespace fs = std::filesystem;
  const fs::path dir = test::tempDir("wos_test_online_walk");
  fs::remove_all(dir);
  const fs::path scenarioPath = dir / "small.yaml";
  fs::create_directories(dir);
  { std::ofstream(scenarioPath) << toYaml(smallWorld()); }
  OnlineRequest r;
  r.walk.scenarioPath = scenarioPath.string();
  r.walk.runDirectory = (dir / "run").string();
  r.walk.snapshots = 0;
  r.walk.video = false;
  r.online = testOptions();
  OnlineReport report;
  const WalkSummary s = runOnlineWalk(r, &report);

  // Several replans; frontier plans first (G is not in M_z^0); the map grows.
  ASSERT_GE(report.invocations.size(), 5u);
  EXPECT_EQ(report.invocations.front().stats.outcome, planning::PlannerStatus::Frontier);
  EXPECT_GT(report.invocations.back().knownCells, report.invocations.front().knownCells);
  EXPECT_GT(report.finalKnownCells, report.initialKnownCells);
  bool goalPlan = false;
  for (const PlannerInvocation& inv : report.invocations) {
    goalPlan = goalPlan || inv.stats.outcome == planning::PlannerStatus::ExactSolution;
  }
  EXPECT_TRUE(goalPlan) << "no invocation found a plan to G";
  EXPECT_FALSE(s.fell) << s.fallReason;
  // The executed plan ends in G, and the last touch-down lands in G or within 2 cm of it (the
  // planner stops at the first stance in G, often within a centimetre of its border, and the
  // measured landings differ from the planned footsteps by up to ~1 cm).
  {
    nlohmann::json steps;
    std::ifstream(fs::path(r.walk.runDirectory) / "footsteps.json") >> steps;
    const GoalRegion goal = smallWorld().goal;
    ASSERT_FALSE(steps["planned"].empty());
    ASSERT_FALSE(steps["landed"].empty());
    const auto& last = steps["planned"].back();
    EXPECT_TRUE(goal.contains(Vec2(last["x"], last["y"]))) << report.endReason;
    const auto& landed = steps["landed"].back();
    EXPECT_LT((Vec2(landed["x"], landed["y"]) - goal.center).norm(), goal.radius + 0.02);
  }
  // plan.json: the executed plan, as wos walk --plan reads it.
  {
    nlohmann::json planned, steps;
    std::ifstream(fs::path(r.walk.runDirectory) / "plan.json") >> planned;
    std::ifstream(fs::path(r.walk.runDirectory) / "footsteps.json") >> steps;
    const FootstepPlan back = planning::planFromJson(planned, "plan.json");
    EXPECT_EQ(back.footsteps.size(), steps["planned"].size());
    EXPECT_EQ(back.steps.size() + 2, back.footsteps.size());
    EXPECT_EQ(planned["scenario"], smallWorld().name);
  }
  EXPECT_GE(s.stepsTaken, 15);  // 4.6 m at <= 0.24 m per step, footsteps alternating

  // planner.csv: a header and one row per invocation, with the documented columns.
  const auto csv = readCsv((fs::path(r.walk.runDirectory) / "planner.csv").string());
  ASSERT_EQ(csv.size(), report.invocations.size() + 1);
  EXPECT_EQ(csv[0][0], "j");
  EXPECT_EQ(csv[0][2], "outcome");
  EXPECT_EQ(csv[0][8], "goal_or_frontier");
  EXPECT_EQ(csv[1][2], "frontier");
  // summary.json: the off-line fields and the on-line ones.
  nlohmann::json j;
  std::ifstream(fs::path(r.walk.runDirectory) / "summary.json") >> j;
  EXPECT_EQ(j["online"], true);
  EXPECT_EQ(j["invocations"], report.invocations.size());
  EXPECT_EQ(j["steps_taken"], s.stepsTaken);
  EXPECT_EQ(j["reached_goal"], s.reachedGoal);
  EXPECT_TRUE(fs::exists(fs::path(r.walk.runDirectory) / "map.png"));
  EXPECT_TRUE(fs::exists(fs::path(r.walk.runDirectory) / "walk.png"));
  EXPECT_TRUE(fs::exists(fs::path(r.walk.runDirectory) / "log.csv"));
  fs::remove_all(dir);
}

TEST(OnlineWalkSlow, ExecutedFootstepsAreValidOnTheTrueMap) {
  const Scenario s = smallWorld();
  OnlineOptions o = testOptions();
  o.maxSimTime = 25.0;  // part of the way is enough
  OnlineWalk walk(s, sim::readTextFile(sim::defaultRobotModelPath()), o);
  walk.run();
  ASSERT_GE(walk.loop().outcome().stepsTaken, 6) << walk.report().endReason;
  expectValidOnTrueMap(s, walk.loop());
  // The gaze law ran and brought the subgoal into the image (it is out of reach of the neck
  // when it lies in the camera's blind zone, nearer than ~1.3 m).
  ASSERT_GT(walk.report().gazeFrames, 0);
  EXPECT_GT(walk.report().subgoalInView, walk.report().gazeFrames / 10);
}

// A crate that appears across the current plan: the mapper registers it, UpdateTree removes the
// vertices on it, and the executed footsteps avoid it.
TEST(OnlineWalkSlow, ReplansAroundAnObstacleAppearingOnThePlan) {
  Scenario s = smallWorld();
  s.patches.pop_back();          // no static crate
  s.goal = {Vec2(3.4, 0), 0.5};  // visible from the start: a plan to G at once
  MovingObstacle m;
  m.patch.center = Vec2(2.0, 0.0);  // on the straight line to G
  m.patch.size = Vec2(0.5, 0.8);
  m.patch.height = 0.4;
  m.patch.name = "dropped crate";
  m.appearAt = 4.0;
  s.movingObstacles.push_back(m);
  OnlineOptions o = testOptions();
  o.maxSimTime = 50.0;
  OnlineWalk walk(s, sim::readTextFile(sim::defaultRobotModelPath()), o);
  walk.run();
  const OnlineReport& r = walk.report();
  // After it appears, some invocation removes vertices (UpdateTree on a map that shows it).
  std::size_t removedAfter = 0;
  for (const PlannerInvocation& inv : r.invocations)
    if (inv.simTime > m.appearAt) removedAfter += inv.stats.removedVertices;
  EXPECT_GT(removedAfter, 0u);
  const ElevationMap finalMap = walk.map();
  EXPECT_NEAR(finalMap.elevation(m.patch.center), 0.4, 0.05) << "the crate was not mapped";
  // No executed footstep touches the crate.
  const OrientedRect crate{m.patch.center, 0.0, m.patch.size.x(), m.patch.size.y()};
  const std::vector<Footstep>& landed = walk.loop().outcome().landings;
  for (const Footstep& f : landed) {
    for (const Vec2& c : footprintOf(f.xy(), f.theta, s.foot).corners())
      EXPECT_FALSE(crate.contains(c))
          << "a touch-down at (" << f.position.x() << ", " << f.position.y() << ") is on the crate";
  }
  EXPECT_FALSE(walk.loop().outcome().fell) << walk.loop().outcome().fallReason;
  EXPECT_TRUE(r.reachedGoal) << r.endReason;
}

// A bundled scenario walked on-line as the CI walks it: from a map holding only the stance area
// and what the camera sees at the start, an iteration budget of 6000 per invocation (the same
// run on every machine), r_b 0.32 m, friction 0.5; then the checks every such walk must pass: no
// fall, the goal reached, the map grown from M_z^0, a good walk by the strict definition, the
// feet landed within 2 cm of the plans.
struct ScenarioWalk {
  Scenario scenario;
  std::unique_ptr<OnlineWalk> walk;
  const OnlineReport& report() const { return walk->report(); }
};

// `robotProfile`: "" for the bundled hrp4like model, else a robot profile, whose sole, body radii
// and planner parameters are used as `wos walk --online --robot` uses them.
ScenarioWalk walkScenarioOnline(const std::string& name, const std::string& robotProfile = "") {
  const char* data = std::getenv("WOS_DATA_DIR");
  EXPECT_NE(data, nullptr);
  ScenarioWalk w;
  w.scenario = loadScenario(std::string(data ? data : ".") + "/scenarios/" + name + ".yaml");
  // What `wos walk --online` does by default (the structured-light depth noise, the estimated
  // state, relocalization at every touch-down), at issue 13's friction of 0.5.
  OnlineOptions o;
  o.iterationsPerStep = 6000;
  std::optional<sim::Robot> robot;
  if (robotProfile.empty()) {
    applyBodyModel(WalkRequest{}, o.planner);  // what wos walk --online plans with
  } else {
    robot = sim::readRobot(robotProfile);
    const WalkRequest wr = forRobot(WalkRequest{}, *robot, w.scenario);
    o.loop = wr.loop;
    o.planner = withRobotParameters(o.planner, *robot);
    applyBodyModel(wr, o.planner);
  }
  o.loop.frictionOverride = 0.5;
  o.maxSimTime = 300.0;
  // The wall-time cap of a Fig. 17 stop's unlimited planning: generous, since CI runs two slow
  // tests at a time (with 30 s the on-line Corridor's one stop found no plan under that load).
  o.stopPlanningCap = 120.0;
  w.walk = robot ? std::make_unique<OnlineWalk>(w.scenario, *robot, o)
                 : std::make_unique<OnlineWalk>(w.scenario,
                                                sim::readTextFile(sim::defaultRobotModelPath()), o);
  w.walk->run();
  const OnlineReport& r = w.report();
  const WalkLoop& loop = w.walk->loop();
  EXPECT_FALSE(loop.outcome().fell) << loop.outcome().fallReason;
  EXPECT_TRUE(r.reachedGoal) << r.endReason;
  EXPECT_FALSE(r.invocations.empty());
  if (!r.invocations.empty()) {
    EXPECT_GT(r.invocations.back().knownCells, 3 * r.initialKnownCells);
  }
  // A good walk by the strict definition (no flight, slip, force, friction, riser, torque and
  // speed within the thresholds), and the feet really landed where the plans put them: the leg
  // odometry's drift (20 cm over the Corridor without relocalization, measured on 2026-12-22)
  // is taken out at every touch-down, its yaw too (without the yaw fix the Corridor's feet
  // landed 25 mm off; with it 5.7 mm, measured on 2026-12-22).
  WalkSummary summary;
  fillSummary(loop, loop.plan(), w.scenario.goal, summary);
  EXPECT_TRUE(summary.quality.passed) << ::testing::PrintToString(summary.quality.failures);
  // No joint at its torque limit at any time: the initial downward look is a quintic of the neck
  // pitch, not a step of its set point (a step held NECK_P at its limit for 12 ms).
  EXPECT_EQ(summary.quality.saturationTime, 0.0) << summary.quality.maxTorqueJoint;
  EXPECT_GT(summary.relocalizations, 0);
  EXPECT_LT(summary.maxTrueLandingError, 0.02);
  return w;
}

// Issue 14: the second robot (g1like, no neck: its gaze turns the waist) walks the on-line Maze
// to the goal, a good walk by the strict definition (measured on 2026-12-25 at friction 0.7:
// 76 steps, 113 s).
TEST(OnlineWalkSlow, TheSecondRobotWalksTheMazeOnLine) {
  const char* data = std::getenv("WOS_DATA_DIR");
  ASSERT_NE(data, nullptr);
  const ScenarioWalk w = walkScenarioOnline("maze", std::string(data) + "/robots/g1like.yaml");
  EXPECT_EQ(w.walk->loop().simulation().layout().jointCount, 29);
  EXPECT_GT(w.report().gazeFrames, 0);
}

// The paper's dynamic Maze (Fig. 16): the robot reaches the goal although a
// crate slides in front of it at 38 s (data/scenarios/maze_dynamic.yaml), which the planner must
// see and go round.
TEST(OnlineWalkSlow, DynamicMazeIsWalkedToTheGoal) {
  const ScenarioWalk w = walkScenarioOnline("maze_dynamic");
  ASSERT_FALSE(w.scenario.movingObstacles.empty());
  // The moving obstacles invalidated parts of the tree after they appeared.
  double latest = 0.0;
  for (const MovingObstacle& m : w.scenario.movingObstacles) latest = std::max(latest, m.appearAt);
  std::size_t removedAfter = 0;
  for (const PlannerInvocation& inv : w.report().invocations)
    if (inv.simTime > latest) removedAfter += inv.stats.removedVertices;
  EXPECT_GT(removedAfter, 0u);
}

// The paper's on-line Corridor (Fig. 15): the robot starts facing the closed end
// of a dead-end corridor; it must explore out of it, over the staircase and round the crates.
TEST(OnlineWalkSlow, CorridorIsWalkedToTheGoal) {
  const ScenarioWalk w = walkScenarioOnline("corridor");
  // The goal was not in M_z^0: the first plans led to the frontier, the last ones into G.
  const auto& inv = w.report().invocations;
  ASSERT_FALSE(inv.empty());
  EXPECT_EQ(inv.front().stats.outcome, planning::PlannerStatus::Frontier);
  EXPECT_EQ(inv.back().stats.outcome, planning::PlannerStatus::ExactSolution);
}

// The landing repair (docs/online.md) on a recorded route: the on-line Corridor as CI walks it,
// but without the localization's yaw fix (WalkLoopOptions::maxRelocalizationYawStep = 0, as
// before 2026-12-22 noon). On that route the landing of step 34 was planned on the 0.16 m tread
// with its toe 2.3 cm past the edge, whose far side was still unknown; the next map showed it,
// and the walk ended with invalid_start. With the repair the landing moves by a few cm during
// its swing and the walk goes on (measured: 4 cm, then the goal in 62 steps).
TEST(OnlineWalkSlow, LandingRepairMovesALandingTheNewMapShowsOffItsTread) {
  const char* data = std::getenv("WOS_DATA_DIR");
  ASSERT_NE(data, nullptr);
  const Scenario s = loadScenario(std::string(data) + "/scenarios/corridor.yaml");
  OnlineOptions o;
  o.iterationsPerStep = 6000;
  applyBodyModel(WalkRequest{}, o.planner);
  o.loop.frictionOverride = 0.5;
  o.loop.maxRelocalizationYawStep = 0.0;
  // The route as it was recorded: MuJoCo's soft friction (impratio 1), the swing retiming up to
  // 1.5 s, the off-line swing rules and the initial look as a step of the neck's set point, the
  // defaults until 2026-12-25 (with today's the feet slip less, the swings differ, the first
  // frames see other ground, the planner moves footsteps onto treads, and no landing of this
  // route needs a repair).
  o.loop.contact.impratio = 1.0;
  o.loop.maxSingleSupport = 1.5;
  o.onlineSwingRules = false;
  o.initialLookRamp = 0.0;
  o.planner.adjustment.enabled = 0;  // no foothold adjustment on-line (until 2026-12-25 15:00)
  o.maxSimTime = 60.0;
  o.stopPlanningCap = 120.0;
  OnlineWalk walk(s, sim::readTextFile(sim::defaultRobotModelPath()), o);
  // Until the repair, then 5 s more.
  double until = o.maxSimTime;
  while (walk.step()) {
    if (walk.report().landingRepairs > 0 && until == o.maxSimTime) until = walk.loop().time() + 5.0;
    if (walk.loop().time() > until) break;
  }
  const OnlineReport& r = walk.report();
  ASSERT_EQ(r.landingRepairs, 1) << r.endReason;
  EXPECT_GT(r.maxLandingRepair, 0.0);
  EXPECT_LE(r.maxLandingRepair, o.sensor.landingRepairReach + 1e-9);
  EXPECT_EQ(walk.loop().outcome().landingRepairs, 1);
  EXPECT_NE(r.endReason, "invalid_start");
  EXPECT_FALSE(walk.loop().outcome().fell) << walk.loop().outcome().fallReason;
  // The refused invocation, then the one from the repaired stance for the same step.
  bool refusedThenPlanned = false;
  for (std::size_t i = 0; i + 1 < r.invocations.size(); ++i)
    refusedThenPlanned |=
        r.invocations[i].stats.outcome == planning::PlannerStatus::InvalidStart &&
        r.invocations[i + 1].step == r.invocations[i].step &&
        r.invocations[i + 1].stats.outcome != planning::PlannerStatus::InvalidStart;
  EXPECT_TRUE(refusedThenPlanned);
  EXPECT_EQ(walk.loop().plan().validate(), "");
}

// Maze with the structured-light depth noise: the Kalman height fusion must give a map on which the
// sensor-based planner finds its way (most known cells within 2 cm of the truth).
TEST(OnlineWalkSlow, MazeWithDepthNoiseIsWalkedToTheGoal) {
  const ScenarioWalk w = walkScenarioOnline("maze");
  EXPECT_LT(w.report().mapErrorAbove2cm, 0.1);
}

}  // namespace
}  // namespace wos::pipeline
