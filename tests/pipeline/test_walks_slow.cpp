// Whole walks in MuJoCo (label "slow"): turning on the spot, side steps with turns, a step up
// planned once by the RRT* planner (stored), and complete scenarios (Rod, Spacious) from stored
// plans.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../planning/plan_checker.hpp"
#include "walk_test_util.hpp"
#include "wos/core/angles.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos_test_temp.hpp"

namespace wos::pipeline {
namespace {

std::string robot() {
  return sim::readTextFile(sim::defaultRobotModelPath());
}

// A stored plan.json from data/plans.
FootstepPlan loadPlan(const std::string& name) {
  const std::string path = std::string(WOS_SOURCE_DIR) + "/data/plans/" + name;
  return planning::planFromJson(nlohmann::json::parse(sim::readTextFile(path)), path);
}

// The planner parameters `wos walk` plans with: its body model (r_b, r_s) and its enlarged
// footprint (the stored plans' too).
planning::PlannerParameters walkPlannerParameters() {
  planning::PlannerParameters p;
  applyBodyModel(WalkRequest{}, p);
  p.footprintMargin = WalkRequest{}.footprintMargin;
  return p;
}

// A primitive of the paper's catalogue relative to the support foot: forward dx, lateral dy
// (towards the swing side) [m], yaw dtheta (towards the swing side) [rad].
struct Primitive {
  double dx, dy, dtheta;
};

FootstepPlan planFrom(const std::vector<Primitive>& primitives, double apex) {
  FootstepPlan plan = testing::straightPlan(0, 0.0, apex, [](double) { return 0.0; });
  for (const Primitive& p : primitives) {
    const Footstep& support = plan.footsteps.back();
    const Footstep& from = plan.footsteps[plan.footsteps.size() - 2];
    const double side = from.foot == Foot::Left ? 1.0 : -1.0;
    const double c = std::cos(support.theta), s = std::sin(support.theta);
    Footstep to = from;
    to.position =
        support.position + Vec3(c * p.dx - s * side * p.dy, s * p.dx + c * side * p.dy, 0);
    to.theta = wrapAngle(support.theta + side * p.dtheta);
    SwingTrajectory swing;
    swing.from = from;
    swing.to = to;
    swing.apexHeight = apex;
    plan.footsteps.push_back(to);
    plan.steps.push_back(swing);
  }
  return plan;
}

void expectLandings(const WalkOutcome& o, const FootstepPlan& plan, double position, double yaw) {
  ASSERT_EQ(o.landings.size(), plan.stepCount());
  for (std::size_t i = 0; i < o.landings.size(); ++i) {
    const Footstep& want = plan.footsteps[i + 2];
    EXPECT_LT((o.landings[i].position - want.position).norm(), position) << "step " << i + 1;
    EXPECT_LT(std::abs(angleDiff(o.landings[i].theta, want.theta)), yaw) << "step " << i + 1;
  }
}

TEST(WalkLoopSlow, TurnsInPlace) {
  // Eight steps turning 0.4 rad each time the left foot swings: 1.6 rad in all.
  std::vector<Primitive> u;
  for (int i = 0; i < 8; ++i) u.push_back({0.0, 0.2, i % 2 == 0 ? 0.0 : 0.4});
  const FootstepPlan plan = planFrom(u, 0.03);
  ASSERT_EQ(plan.validate(), "");
  WalkLoop loop(testing::floorScenario(), robot(), plan);
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  expectLandings(o, plan, 0.03, 0.05);
  EXPECT_NEAR(std::abs(o.landings.back().theta), 1.6, 0.05);
  EXPECT_LT(o.maxComTrackingError, 0.03);
  EXPECT_LT(o.maxFrictionRatio, 0.3);
}

TEST(WalkLoopSlow, WalksTheCatalogue) {
  // Forward, backward, wide and narrow, turning: the paper's primitives in sequence.
  const std::vector<Primitive> u = {
      {0.2, 0.2, 0.0}, {0.16, 0.3, 0.0},  {0.08, 0.25, 0.4}, {0.08, 0.2, 0.0}, {0.2, 0.3, 0.4},
      {0.0, 0.2, 0.0}, {-0.08, 0.2, 0.0}, {-0.08, 0.3, 0.0}, {0.16, 0.2, 0.0}, {0.0, 0.2, 0.0}};
  const FootstepPlan plan = planFrom(u, 0.03);
  ASSERT_EQ(plan.validate(), "");
  WalkLoop loop(testing::floorScenario(), robot(), plan);
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  expectLandings(o, plan, 0.04, 0.06);
  EXPECT_LT(o.maxFrictionRatio, 0.5);
}

TEST(WalkLoopSlow, ClimbsAStep) {
  // A 0.08 m step whose riser is at x = 0.6, and a plan for it found once by the RRT* planner
  // (data/plans/climb_step.json, from data/plans/climb_step.yaml, the same terrain): with the
  // 0.25 m sole no forward primitive spans the riser, so the plan turns the feet to climb. The
  // plan is stored so that this test does not change with the planner; it is checked here for
  // R1-R3 against the scenario by the planner tests' independent checker.
  Scenario s = testing::floorScenario(0.6);
  s.goal = {Vec2(1.4, 0.0), 0.3};
  const FootstepPlan plan = loadPlan("climb_step.json");
  ASSERT_GT(plan.stepCount(), 2u);
  const ElevationMap map = buildElevationMap(s);
  const std::vector<std::string> violations =
      planning::ptest::checkPlan(map, planning::PlannerParameters{}, s.foot, plan);
  EXPECT_TRUE(violations.empty()) << violations.front();
  EXPECT_TRUE(touchdownInGoal({plan.footsteps.back()}, s.goal));
  WalkLoop loop(s, robot(), plan);
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  EXPECT_EQ(o.stepsTaken, static_cast<int>(plan.stepCount()));
  ASSERT_FALSE(o.landings.empty());
  // On the step (0.08 m), not on the floor: the sole site is measured at the planned end of the
  // swing, when the sole may still be settling up to ~1.5 cm above the tread.
  EXPECT_NEAR(o.landings.back().position.z(), 0.08, 0.02);
  expectLandings(o, plan, 0.05, 0.06);
  EXPECT_TRUE(touchdownInGoal(o.landings, s.goal));
}

// Every stored walk plan (data/plans/walks) holds R1-R3 with the body the walks plan with: the
// midpoint cylinder r_b and the support body disc r_s about each landing, so that no stored walk
// depends on the torso missing a wall the planner did not see.
TEST(StoredWalkPlans, HoldTheBodyTheWalksPlanWith) {
  const planning::PlannerParameters params = walkPlannerParameters();
  ASSERT_GT(params.body.rS, 0.0);
  int plans = 0;
  for (const char* scenario : {"rod", "ditch", "corridor", "maze", "spacious"})
    for (int seed = 1; seed <= 6; ++seed) {
      const std::string name = std::string(scenario) + "_seed" + std::to_string(seed) + ".json";
      if (!std::filesystem::exists(std::string(WOS_SOURCE_DIR) + "/data/plans/walks/" + name))
        continue;
      const Scenario s =
          loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/" + scenario + ".yaml");
      const std::vector<std::string> violations = planning::ptest::checkPlan(
          buildElevationMap(s), params, s.foot, loadPlan("walks/" + name));
      EXPECT_TRUE(violations.empty()) << name << ": " << violations.front();
      ++plans;
    }
  EXPECT_EQ(plans, 25);
}

// A paper scenario walked from a stored plan (data/plans/walks, the plans of the walk table in
// docs/benchmarks.md), so that the test depends neither on planner timing nor on planner changes;
// the plan is first checked for R1-R3 (with the body radius the walks plan with) by the planner
// tests' independent checker.
void walksStoredPlanToTheGoal(const std::string& scenarioName, const std::string& planName,
                              double landingTolerance = 0.05) {
  const Scenario s =
      loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/" + scenarioName + ".yaml");
  const FootstepPlan plan = loadPlan("walks/" + planName);
  const std::vector<std::string> violations =
      planning::ptest::checkPlan(buildElevationMap(s), walkPlannerParameters(), s.foot, plan);
  ASSERT_TRUE(violations.empty()) << violations.front();
  ASSERT_TRUE(touchdownInGoal({plan.footsteps.back()}, s.goal));
  const WalkSummary w = walkPlan(s, robot(), plan, WalkLoopOptions{});
  EXPECT_FALSE(w.fell) << w.fallReason;
  EXPECT_TRUE(w.reachedGoal);
  EXPECT_EQ(w.stepsTaken, w.stepsPlanned);
  // The CoM against IS-MPC's reference, height included: the height schedule lowers it by up to
  // 8 cm where a leg cannot reach (stepping down; WalkLoopOptions::comHeightScheduleWindow).
  EXPECT_LT(w.maxComTrackingError, 0.09);
  EXPECT_LT(w.maxLandingError, landingTolerance);
  // The strict definition of a good walk (walk_quality.hpp) at friction 0.7 with the motors'
  // exact torque and speed limits, each part checked on its own so that a failure names it.
  EXPECT_DOUBLE_EQ(w.friction, 0.7);
  const WalkQualityThresholds t;
  EXPECT_EQ(w.quality.flights, 0) << w.quality.longestFlight;
  EXPECT_DOUBLE_EQ(w.quality.riserTime, 0.0) << w.quality.maxRiserForce;
  EXPECT_LT(w.quality.frictionP99, t.maxFrictionP99);
  EXPECT_LE(w.quality.maxTorqueRatio, 1.0 + 1e-6) << w.quality.maxTorqueJoint;
  EXPECT_LT(w.quality.medianSlip, t.maxMedianSlip);
  EXPECT_LT(w.quality.maxSlip, t.maxSlip);
  EXPECT_LE(w.quality.maxSpeedRatio, t.maxSpeedRatio) << w.quality.maxSpeedJoint;
  EXPECT_LT(w.quality.peakNormalForce, t.maxPeakNormalForce);
  EXPECT_TRUE(w.success) << (w.quality.failures.empty() ? "" : w.quality.failures.front());
  // Where the feet really landed (the simulator's soles): the localization fixes keep the leg
  // odometry's drift out (measured on the 25 stored walks at friction 0.5: at most 2.2 mm).
  EXPECT_LT(w.maxTrueLandingError, landingTolerance);
  EXPECT_GT(w.relocalizations, 0);
}

TEST(WalkScenario, RodFromAStoredPlanReachesTheGoal) {
  // Rod, the shortest scenario: 17 steps, over the rod, up and down the three treads.
  walksStoredPlanToTheGoal("rod", "rod_seed1.json");
}

TEST(WalkScenario, DitchFromAStoredPlanReachesTheGoal) {
  // Ditch: 23 steps, down into the ditch (0.1 and 0.2 m) and out again, with a 0.1 m step up
  // that drove the swing ankle into its limit while the swing sole's tilt was in the IK's level 1
  // (1.81 x the weight; re-planned 2026-12-18 with the support body disc). Landing tolerance
  // 7 cm: the landings are measured at the planned end of the swing, when a foot stepping down
  // may still be settling.
  walksStoredPlanToTheGoal("ditch", "ditch_seed3.json", 0.07);
}

TEST(WalkScenario, SpaciousFromAStoredPlanReachesTheGoal) {
  walksStoredPlanToTheGoal("spacious", "spacious_seed4.json");
}

TEST(WalkScenario, APushIsSurvivedOnlyWithStepAdjustment) {
  // Spacious 4, the single support of its 4th step (on the right foot), pushed for 0.1 s half-way
  // through it towards the swing foot's side: 15.5 N s on the waist, the estimated state, friction
  // 0.7, the default controller (stabiliser on). Step adjustment (on by default) moves the
  // landing out and brings it forward, and the robot walks on to the goal; without it the robot
  // falls (measured on 2026-12-22 with the stabiliser on and the swing feedback gain 2, the
  // push's start and direction rounded: with step adjustment 14 to 17 N s reach the goal,
  // without it 14 does and 15 to 17 fall; docs/benchmarks-history.md, "The stabiliser on by
  // default").
  const Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml");
  const FootstepPlan plan = loadPlan("walks/spacious_seed4.json");
  const std::size_t step = 3;  // the 4th step: f^4 -> f^6 over f^5
  const WalkLoop probe(s, robot(), plan, WalkLoopOptions{});
  const double start = probe.stepStart(step);
  const double singleSupport = probe.plan().steps[step].singleSupportDuration;
  const double heading = plan.footsteps[step + 1].theta;
  ASSERT_EQ(plan.footsteps[step + 1].foot, Foot::Right);
  // +y of the support sole's frame: towards the left, the swing foot's side.
  const Vec2 towardSwing = Eigen::Rotation2Dd(heading) * Vec2(0.0, 1.0);
  WalkLoopOptions with;
  ASSERT_TRUE(with.stepAdjustment);  // the defaults
  ASSERT_TRUE(with.stabilizer);
  with.pushes.push_back({start + 0.5 * singleSupport,
                         Vec3(155.0 * towardSwing.x(), 155.0 * towardSwing.y(), 0), 0.1});
  WalkLoopOptions without = with;
  without.stepAdjustment = false;
  const WalkSummary a = walkPlan(s, robot(), plan, with);
  const WalkSummary b = walkPlan(s, robot(), plan, without);
  EXPECT_FALSE(a.fell) << a.fallReason;
  EXPECT_TRUE(a.reachedGoal);
  EXPECT_GE(a.stepAdjustment.landingAdjustments, 1);
  EXPECT_GT(a.stepAdjustment.maxLandingShift, 0.02);
  EXPECT_GE(a.stepAdjustment.advancedTouchdowns, 1);
  EXPECT_TRUE(b.fell) << "survived without step adjustment too";
  EXPECT_EQ(b.stepAdjustment.landingAdjustments, 0);
}

TEST(WalkScenario, APushTowardsTheSupportFootsOuterSideIsSurvivedOnlyByWaiting) {
  // The same single support pushed three quarters through it the other way, towards the support
  // foot's outer side, where no landing of the swing foot widens the support: 15.5 N s. The
  // step adjustment puts the touch-down off, the right foot carrying the ZMP on its outer edge
  // until the DCM is back, and the robot walks on; with the delay off it falls (measured on
  // 2026-12-22: with it 14.5, 15.5 and 16.5 N s reach the goal, without it all three fall).
  const Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml");
  const FootstepPlan plan = loadPlan("walks/spacious_seed4.json");
  const std::size_t step = 3;
  const WalkLoop probe(s, robot(), plan, WalkLoopOptions{});
  const double start = probe.stepStart(step);
  const double singleSupport = probe.plan().steps[step].singleSupportDuration;
  ASSERT_EQ(plan.footsteps[step + 1].foot, Foot::Right);
  const Vec2 outward = Eigen::Rotation2Dd(plan.footsteps[step + 1].theta) * Vec2(0.0, -1.0);
  WalkLoopOptions with;
  ASSERT_GT(with.stepAdjustmentSettings.maxDelay, 0.0);  // the defaults
  with.pushes.push_back(
      {start + 0.75 * singleSupport, Vec3(155.0 * outward.x(), 155.0 * outward.y(), 0), 0.1});
  WalkLoopOptions without = with;
  without.stepAdjustmentSettings.maxDelay = 0.0;
  const WalkSummary a = walkPlan(s, robot(), plan, with);
  const WalkSummary b = walkPlan(s, robot(), plan, without);
  EXPECT_FALSE(a.fell) << a.fallReason;
  EXPECT_TRUE(a.reachedGoal);
  EXPECT_GE(a.stepAdjustment.delayedTouchdowns, 1);
  EXPECT_GT(a.stepAdjustment.maxTimingDelay, 0.05);
  EXPECT_LE(a.stepAdjustment.maxTimingDelay, with.stepAdjustmentSettings.maxDelay + 1e-9);
  EXPECT_TRUE(b.fell) << "survived without the delay too";
  EXPECT_EQ(b.stepAdjustment.delayedTouchdowns, 0);
}

TEST(WalkScenario, LocalizationFixesKeepTheLegOdometrysDriftOutOfTheLandings) {
  // Maze 5 (75 s, 43 steps) with the estimated state: the leg odometry latches every landing
  // relative to the other foot, and the small slips of each stance add up. Without localization
  // the feet landed up to 9.5 mm from the plan (where the controller believed them within 3 mm);
  // with the default fixes (30 Hz, taken out at each touch-down) within 1.7 mm (measured on
  // 2026-12-22 at friction 0.5, the plan of r_s = 0.25 m; the plan of r_s = 0.22 m: 17 and
  // 2.2 mm).
  const Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/maze.yaml");
  const FootstepPlan plan = loadPlan("walks/maze_seed5.json");
  WalkLoopOptions with;
  with.frictionOverride = 0.5;
  // MuJoCo's soft friction (impratio 1, the default until 2026-12-25) and the swing retiming of
  // then: the slips that make the odometry drift. (With the default impratio 10 the feet barely
  // slip, and without the fixes they landed within 3.9 mm.)
  with.contact.impratio = 1.0;
  with.maxSingleSupport = 1.5;
  ASSERT_GT(with.localizationRate, 0.0);  // the default
  ASSERT_FALSE(with.groundTruthState);
  WalkLoopOptions without = with;
  without.localizationRate = 0.0;
  const WalkSummary a = walkPlan(s, robot(), plan, with);
  const WalkSummary b = walkPlan(s, robot(), plan, without);
  ASSERT_TRUE(a.reachedGoal);
  ASSERT_TRUE(b.reachedGoal);
  EXPECT_LT(a.maxTrueLandingError, 0.005);
  EXPECT_GT(a.relocalizations, 0);
  EXPECT_LT(a.maxRelocalization, 0.005);  // each fix moves the estimate by little: no jump
  // Without the fixes the feet land more than twice as far from the plan, and over 7 mm.
  EXPECT_GT(b.maxTrueLandingError, 2.0 * std::max(a.maxTrueLandingError, 0.0035));
  EXPECT_EQ(b.relocalizations, 0);
  // The controller's own belief is about as good either way: the drift is invisible to it.
  EXPECT_LT(b.maxLandingError, 0.006);
}

TEST(WalkScenario, CorridorFromAStoredPlanReachesTheGoal) {
  // Corridor: 39 steps along the walls and over its treads. (Seed 2 strikes a riser edge once.)
  walksStoredPlanToTheGoal("corridor", "corridor_seed4.json");
}

// A world imported as an elevation map (scenario field terrain.map): Rod's rasterised map saved
// with saveElevationMap, a scenario naming it with Rod's start and goal. The planner sees the same
// map as on Rod (the same seed and iterations give the same plan), the simulator boxes of its
// cells, and the plan is walked to the goal as a good walk at the default friction.
TEST(WalkScenario, RodImportedAsAnElevationMapIsPlannedAndWalked) {
  const Scenario rod = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/rod.yaml");
  const std::filesystem::path dir = test::tempDir("wos_test_terrain_map_walk");
  const ElevationMap rodMap = buildElevationMap(rod);
  saveElevationMap(rodMap, (dir / "rod.json").string());
  const auto pose = [](const FootPose& p) {
    return fmt::format("[{}, {}, {}]", p.xy.x(), p.xy.y(), p.yaw);
  };
  const std::string yaml = fmt::format(
      "name: rod_map\nterrain: {{map: rod.json}}\nstart: {{left: {}, right: {}, swing: {}}}\n"
      "goal: {{center: [{}, {}], radius: {}}}\n",
      pose(rod.startLeft), pose(rod.startRight), rod.startSwing == Foot::Left ? "left" : "right",
      rod.goal.center.x(), rod.goal.center.y(), rod.goal.radius);
  { std::ofstream(dir / "rod_map.yaml") << yaml; }
  const Scenario s = loadScenario((dir / "rod_map.yaml").string());
  ASSERT_TRUE(s.terrain);
  ASSERT_TRUE(s.patches.empty());
  const ElevationMap map = buildElevationMap(s);
  ASSERT_EQ(map.elevationLayer().size(), rodMap.elevationLayer().size());
  ASSERT_EQ(std::memcmp(map.elevationLayer().data(), rodMap.elevationLayer().data(),
                        sizeof(float) * static_cast<std::size_t>(map.elevationLayer().size())),
            0);

  // Planned as `wos walk` plans (its body model and footprint margin, the steps criterion), with
  // an iteration budget so that the outcome does not depend on the machine.
  planning::PlannerParameters params = walkPlannerParameters();
  params.setCriterion(planning::Criterion::Steps);
  const auto planOn = [&](const Scenario& world) {
    planning::FootstepPlanner planner(params, 1);
    EXPECT_EQ(planner.setup(planning::PlanningProblem::fromScenario(world)),
              planning::PlannerStatus::Ready);
    EXPECT_EQ(planner.solve(planning::iterationBudget(20000)),
              planning::PlannerStatus::ExactSolution);
    return planner.bestPlan();
  };
  const auto plan = planOn(s);
  ASSERT_TRUE(plan);
  const auto boxPlan = planOn(rod);
  ASSERT_TRUE(boxPlan);
  ASSERT_EQ(plan->footsteps.size(), boxPlan->footsteps.size());
  for (std::size_t i = 0; i < plan->footsteps.size(); ++i)
    EXPECT_EQ(plan->footsteps[i].position, boxPlan->footsteps[i].position) << i;
  const std::vector<std::string> violations =
      planning::ptest::checkPlan(map, walkPlannerParameters(), s.foot, *plan);
  ASSERT_TRUE(violations.empty()) << violations.front();

  const WalkSummary w = walkPlan(s, robot(), *plan, WalkLoopOptions{});
  std::cout << "rod_map: " << w.stepsTaken << " steps, median slip " << w.quality.medianSlip
            << " m, max slip " << w.quality.maxSlip << " m, peak normal force "
            << w.quality.peakNormalForce << " x weight, max riser force " << w.quality.maxRiserForce
            << " N\n";
  EXPECT_FALSE(w.fell) << w.fallReason;
  EXPECT_TRUE(w.reachedGoal);
  EXPECT_EQ(w.stepsTaken, w.stepsPlanned);
  EXPECT_DOUBLE_EQ(w.friction, 0.7);
  EXPECT_DOUBLE_EQ(w.quality.riserTime, 0.0) << w.quality.maxRiserForce;
  EXPECT_TRUE(w.success) << (w.quality.failures.empty() ? "" : w.quality.failures.front());
}

TEST(WalkScenario, MotorsStayWithinTheirLimitsAtHalfTheArmature) {
  // Ditch 4 with half the armature (lighter rotors): the implicit damping overshoots several
  // motors' limits within one step, and the step is integrated again until every applied torque
  // is within its bound (with at most three re-integrations it reached 1.06x, L_HIP_P).
  const Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/ditch.yaml");
  WalkLoopOptions o;
  o.armatureScale = 0.5;
  // Since the damping is integrated with the constraints (2026-12-17) the walk keeps its motors
  // within 0.6 of their limits, so a push (30 N s forward, in single support) drives them there.
  o.pushes.push_back({5.0, Vec3(300.0, 0.0, 0.0), 0.1});
  const WalkSummary w = walkPlan(s, robot(), loadPlan("walks/ditch_seed4.json"), o);
  EXPECT_GT(w.quality.maxTorqueRatio, 0.99);  // motors do reach their limits
  EXPECT_LE(w.quality.maxTorqueRatio, 1.0 + 1e-9) << w.quality.maxTorqueJoint;
}

}  // namespace
}  // namespace wos::pipeline

namespace wos::pipeline {
namespace {

TEST(SecondRobot, G1likeWalksItsStoredRodPlanUnderTheStrictDefinition) {
  // data/robots/g1like.yaml (a Unitree-G1-like robot, 33.3 kg: docs/robot.md) on its own stored
  // Rod plan (made with its footprint and reach), friction 0.5, estimated state: every criterion
  // of a good walk, with gains, eta and planner lengths derived from its size.
  const sim::Robot g1 = sim::readRobot(std::string(WOS_SOURCE_DIR) + "/data/robots/g1like.yaml");
  ASSERT_TRUE(g1.sole.has_value());
  EXPECT_NEAR(g1.sole->length, 0.18, 1e-4);
  EXPECT_NEAR(g1.sole->width, 0.072, 1e-4);
  Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/rod.yaml");
  s.foot = *g1.sole;
  WalkLoopOptions o;
  o.frictionOverride = 0.5;
  const WalkSummary w = walkPlan(s, g1, loadPlan("g1like/rod_seed1.json"), o);
  EXPECT_TRUE(w.reachedGoal);
  EXPECT_FALSE(w.fell) << w.fallReason;
  EXPECT_TRUE(w.quality.passed) << w.quality.failures.size() << " failures, first: "
                                << (w.quality.failures.empty() ? "" : w.quality.failures[0]);
  EXPECT_TRUE(w.success);
}

}  // namespace
}  // namespace wos::pipeline
