// Continuous foothold adjustment (foothold_adjust) and the stepping-stones scenario.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "plan_checker.hpp"
#include "test_helpers.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/sensor_based_planner.hpp"
#include "wos/planning/termination.hpp"

namespace wos::planning {
namespace {

// A floor of 0.6 x 1.2 m at 0 over a pit, with a 0.3 x 0.2 m block 0.05 m high at its edge
// (x 0.5-0.8, y 0.26-0.46); the support is the left foot at (0.45, 0.6).
Scenario oneStone() {
  Scenario s;
  s.name = "one stone";
  s.bounds = {Vec2(0, 0), Vec2(1.6, 1.2)};
  s.patches.push_back({Vec2(0.3, 0.6), Vec2(0.6, 1.2), 0.0, 0.0, "floor"});
  s.patches.push_back({Vec2(0.65, 0.36), Vec2(0.3, 0.2), 0.0, 0.05, "stone"});
  s.startLeft = {Vec2(0.4, 0.6), 0.0};
  s.startRight = {Vec2(0.4, 0.4), 0.0};
  s.goal = {Vec2(1.4, 0.6), 0.3};
  return s;
}

PlannerParameters adjusting() {
  PlannerParameters p;
  p.adjustment.enabled = 1;
  return p;
}

Footstep at(Foot foot, double x, double y, double z, double theta = 0.0) {
  Footstep f;
  f.foot = foot;
  f.position = Vec3(x, y, z);
  f.theta = theta;
  return f;
}

TEST(FootholdAdjustment, MovesAFootstepHalfOffAStoneOntoItWithinR2) {
  const Scenario s = oneStone();
  const auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  const PlannerParameters p = adjusting();
  const FeasibilityChecker ck(map, p, s.foot);
  const Footstep support = at(Foot::Left, 0.45, 0.6, 0.0);
  // The catalogue's (0.2, -0.3) primitive lands 0.06 m off the stone's centre line: its sole
  // reaches 0.025 m beyond the stone's side onto the floor, and R1 fails.
  const Footstep nominal = at(Foot::Right, 0.65, 0.30, 0.0);
  ASSERT_FALSE(ck.footstepHeight(nominal.xy(), nominal.theta));
  const auto moved = ck.adjustFoothold(nominal, support);
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->foot, Foot::Right);
  EXPECT_NEAR(moved->position.z(), 0.05, 1e-6);
  const auto z = ck.footstepHeight(moved->xy(), moved->theta);
  ASSERT_TRUE(z);
  EXPECT_NEAR(*z, 0.05, 1e-6);
  EXPECT_TRUE(ck.kinematicallyAdmissible(*moved, support));
  const Vec2 d = moved->xy() - nominal.xy();
  EXPECT_LE(std::abs(d.x()), p.adjustment.maxShift + 1e-9);
  EXPECT_LE(std::abs(d.y()), p.adjustment.maxShift + 1e-9);
  EXPECT_LE(std::abs(moved->theta - nominal.theta), p.adjustment.maxRotation + 1e-9);
  // The independent checker's cells agree: every cell under the moved sole is the stone.
  for (const CellIndex& c :
       ptest::cellsUnderRect(*map, footprintOf(moved->xy(), moved->theta, s.foot)))
    EXPECT_NEAR(map->at(c), 0.05f, 1e-6f);
}

TEST(FootholdAdjustment, KeepsTheLimitsItIsGiven) {
  const Scenario s = oneStone();
  const auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  const Footstep support = at(Foot::Left, 0.45, 0.6, 0.0);
  const Footstep nominal = at(Foot::Right, 0.65, 0.30, 0.0);
  PlannerParameters p = adjusting();
  ASSERT_TRUE(FeasibilityChecker(map, p, s.foot).adjustFoothold(nominal, support));
  p.adjustment.maxShift = 0.01;  // the sole must move 0.025 m along y: out of reach
  EXPECT_FALSE(FeasibilityChecker(map, p, s.foot).adjustFoothold(nominal, support));
  p = adjusting();
  p.kinematics.ell = 0.3;      // R2 (Eq. 1): the nominal lands at ell, a move towards the support
  p.kinematics.dyPlus = 0.01;  // of more than 0.01 m is not admissible
  EXPECT_FALSE(FeasibilityChecker(map, p, s.foot).adjustFoothold(nominal, support));
}

TEST(FootholdAdjustment, NeedsMostOfTheSoleOnOneLevel) {
  const Scenario s = oneStone();
  const auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  const FeasibilityChecker ck(map, adjusting(), s.foot);
  const Footstep support = at(Foot::Left, 0.45, 0.6, 0.0);
  // Over the pit beside the block: no cell of the sole is on any level.
  EXPECT_FALSE(ck.adjustFoothold(at(Foot::Right, 0.75, 0.16, 0.0), support));
  // A third of the sole on the floor, the rest over the pit: not "near a standable area".
  EXPECT_FALSE(ck.adjustFoothold(at(Foot::Right, 0.62, 0.16, 0.0), support));
}

TEST(FootholdAdjustment, OnASensedMapMovesTheFootstepOntoAKnownLevelThroughTheNoise) {
  // The one-stone map as an on-line mapper gives it: every height off by up to 4 mm, and the
  // cells beyond x = 0.76 (the stone's far end and one column under the sole) unknown.
  const Scenario s = oneStone();
  ElevationMap noisy = buildElevationMap(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.004f, 0.004f);
  for (int ix = 0; ix < noisy.cellsX(); ++ix)
    for (int iy = 0; iy < noisy.cellsY(); ++iy) {
      const CellIndex c{ix, iy};
      const float z = noisy.at(c);
      if (noisy.center(c).x() > 0.765)
        noisy.set(c, ElevationMap::kUnknown);
      else if (ElevationMap::isGround(z))
        noisy.set(c, z + noise(rng));
    }
  const auto map = std::make_shared<const ElevationMap>(noisy);
  const PlannerParameters p = adjusting();
  const SensedHeightRule rule;  // n-bar 0.9, z-bar 0.02
  const FeasibilityChecker ck(map, p, s.foot, UnknownCells::Ignored, rule.heightTolerance);
  const Footstep support = at(Foot::Left, 0.45, 0.6, 0.0);
  const Footstep nominal = at(Foot::Right, 0.65, 0.30, 0.0);
  ASSERT_FALSE(ck.sensedHeight(nominal.xy(), nominal.theta, 0.0, rule).feasible);
  // Off-line rules see noise as edges: no cell pair of the stone is at one height within 1e-4.
  EXPECT_FALSE(ck.adjustFoothold(nominal, support));
  const auto moved = ck.adjustFoothold(nominal, support, rule, 0.0);
  ASSERT_TRUE(moved);
  const SensedHeight h = ck.sensedHeight(moved->xy(), moved->theta, 0.0, rule);
  EXPECT_TRUE(h.feasible);
  EXPECT_TRUE(h.known);
  EXPECT_NEAR(moved->position.z(), h.z, 1e-12);
  EXPECT_NEAR(moved->position.z(), 0.05, 0.004);
  EXPECT_TRUE(ck.kinematicallyAdmissible(*moved, support));
  // Every known cell under the moved sole is the stone's (independent cell enumeration).
  int known = 0;
  for (const CellIndex& c :
       ptest::cellsUnderRect(*map, footprintOf(moved->xy(), moved->theta, s.foot))) {
    if (std::isnan(map->at(c))) continue;
    ++known;
    EXPECT_NEAR(map->at(c), 0.05f, 0.0041f);
  }
  EXPECT_GT(known, 0);
  // A footstep whose sole is mostly unknown is not "near a standable area": no height to move
  // it onto.
  EXPECT_FALSE(ck.adjustFoothold(at(Foot::Right, 0.76, 0.30, 0.0), support, rule, 0.0));
}

TEST(FootholdAdjustment, OffByDefaultAndInThePlannerWhenOn) {
  // With the paper's parameters the planner never moves a footstep; with foothold_adjust it
  // does, and its plans pass the independent checker (R1-R3 by brute force).
  const Scenario s = ptest::stairsScenario();
  const PlanningProblem prob = PlanningProblem::fromScenario(s);
  for (double on : {0.0, 1.0}) {
    PlannerParameters p;
    p.adjustment.enabled = on;
    FootstepPlanner planner(p, 11);
    ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
    ASSERT_EQ(planner.solve(solutionFound() || iterationBudget(200000)),
              PlannerStatus::ExactSolution);
    planner.solve(iterationBudget(3000));
    ASSERT_EQ(planner.validate(true), "");
    if (on == 0) {
      EXPECT_EQ(planner.statistics().adjusted, 0u);
    } else {
      EXPECT_GT(planner.statistics().adjusted, 0u);
    }
    const auto plan = planner.bestPlan();
    ASSERT_TRUE(plan);
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
    EXPECT_TRUE(bad.empty()) << bad.front();
  }
}

TEST(FootholdMargin, IsTheSolesDistanceToItsLevelsEdgesInWholeCells) {
  const Scenario s = oneStone();
  const auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  PlannerParameters p;
  const FeasibilityChecker ck(map, p, s.foot);
  // The 0.25 x 0.13 m sole centred on the 0.3 x 0.2 m block: 0.025 m of play along x, 0.035 m
  // along y: grown by one cell it still fits, by two it does not.
  EXPECT_NEAR(ck.footholdMargin(at(Foot::Right, 0.65, 0.36, 0.05)), 0.02, 1e-12);
  EXPECT_EQ(ck.footholdMargin(at(Foot::Right, 0.63, 0.36, 0.05)), 0.0);  // 0.005 m from an edge
  EXPECT_EQ(ck.footholdMargin(at(Foot::Right, 0.65, 0.30, 0.05)), 0.0);  // R1 fails
  // On the floor, far from every edge: capped at max_margin.
  EXPECT_NEAR(ck.footholdMargin(at(Foot::Right, 0.3, 0.8, 0.0)), 0.1, 1e-12);
  p.maxMargin = 0.05;
  EXPECT_NEAR(FeasibilityChecker(map, p, s.foot).footholdMargin(at(Foot::Right, 0.3, 0.8, 0.0)),
              0.04, 1e-12);
}

TEST(FootholdMargin, TheCostTermIsThePlannersAndTheCheckersAlike) {
  // weight_margin adds w4 / max(m, min_margin) per landing: the plan's cost recomputed by the
  // independent checker (its own cells, grown by brute force) is the planner's, and the tree's
  // invariants (cost bounds included: minEdgeCost holds l_4's floor) hold.
  const Scenario s = ptest::stairsScenario();
  const PlanningProblem prob = PlanningProblem::fromScenario(s);
  PlannerParameters p;
  p.weights.margin = 0.02;
  p.adjustment.enabled = 1;
  FootstepPlanner planner(p, 5);
  ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(planner.solve(solutionFound() || iterationBudget(200000)),
            PlannerStatus::ExactSolution);
  planner.solve(iterationBudget(3000));
  ASSERT_EQ(planner.validate(true), "");
  const auto plan = planner.bestPlan();
  ASSERT_TRUE(plan);
  const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
  EXPECT_TRUE(bad.empty()) << bad.front();
  const double cost = ptest::planCost(*prob.map, p, prob.foot, *plan);
  EXPECT_NEAR(cost, planner.statistics().bestCost, 1e-9);
  // Every landing pays at least w4 / max_margin, so the cost exceeds the step count.
  EXPECT_GE(cost, static_cast<double>(plan->stepCount()) * (1.0 + 0.02 / p.maxMargin) - 1e-9);
}

// The stones scenario's stones, by row (A-D from -y to +y) and column, as the file lists them.
struct Stone {
  std::string row;
  int column = 0;
  Vec2 center;
};

std::vector<Stone> stonesOf(const Scenario& s) {
  std::vector<Stone> out;
  for (const Patch& p : s.patches)
    if (p.name.rfind("stone ", 0) == 0)
      out.push_back({p.name.substr(6, 1), std::stoi(p.name.substr(7)), p.center});
  return out;
}

std::optional<Vec2> stone(const std::vector<Stone>& stones, const std::string& row, int column) {
  for (const Stone& st : stones)
    if (st.row == row && st.column == column) return st.center;
  return std::nullopt;
}

TEST(StonesScenario, IsSolvableUnderR1ToR3AnExactCheck) {
  // A plan built by hand from the file's stones (shuffle 0.27 m left on the start platform onto
  // rows C and D, cross on C-D's stones, walk into the goal), its swing apexes from Procedure 2,
  // then checked step by step by the independent checker: R1 on every cell, R2's inequalities,
  // the swing sampled densely, the body cylinder. A feasible plan exists, so the scenario is
  // solvable under the paper's R2 -- with the bare sole and with the 0.01 m enlarged one.
  const Scenario s = loadScenario(ptest::scenarioPath("stones"));
  const auto stones = stonesOf(s);
  ASSERT_EQ(stones.size(), 22u);  // 24 places, A2 and B5 missing
  EXPECT_FALSE(stone(stones, "A", 2));
  EXPECT_FALSE(stone(stones, "B", 5));
  const auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  for (double margin : {0.0, 0.01}) {
    PlannerParameters p;
    p.footprintMargin = margin;
    const FeasibilityChecker ck(map, p, s.foot);
    std::vector<Footstep> f;
    const auto add = [&](Foot foot, double x, double y) {
      const auto z = ck.footstepHeight(Vec2(x, y), 0.0);
      ASSERT_TRUE(z) << "R1 fails at (" << x << ", " << y << ")";
      f.push_back(at(foot, x, y, *z));
    };
    add(Foot::Right, s.startRight.xy.x(), s.startRight.xy.y());  // f_swg^ini
    add(Foot::Left, s.startLeft.xy.x(), s.startLeft.xy.y());     // f_sup^ini
    add(Foot::Right, -0.3, -0.08);                               // the shuffle
    add(Foot::Left, -0.3, 0.24);
    add(Foot::Right, -0.3, 0.06);
    add(Foot::Left, -0.135, 0.375);
    for (int j = 0; j <= 11; ++j) {  // the right foot on row C, the left on row D
      const auto c = stone(stones, j % 2 == 0 ? "C" : "D", j);
      ASSERT_TRUE(c) << "column " << j;
      add(j % 2 == 0 ? Foot::Right : Foot::Left, c->x(), c->y());
    }
    const double xLast = f.back().position.x();
    add(Foot::Right, xLast + 0.22, 0.125);
    add(Foot::Left, xLast + 0.44, 0.375);
    add(Foot::Right, xLast + 0.66, 0.125);
    ASSERT_TRUE(s.goal.contains(f.back().xy()));
    FootstepPlan plan;
    plan.footsteps = f;
    for (std::size_t j = 2; j < f.size(); ++j) {
      ASSERT_TRUE(ck.kinematicallyAdmissible(f[j], f[j - 1])) << "R2 at footstep " << j;
      const auto h = ck.swingApex(f[j - 2], f[j]);
      ASSERT_TRUE(h) << "R3 (i) at footstep " << j;
      ASSERT_TRUE(ck.bodyCollisionFree(f[j - 1], f[j])) << "R3 (ii) at footstep " << j;
      plan.steps.push_back(ck.trajectory(f[j - 2], f[j], *h));
    }
    EXPECT_EQ(plan.validate(), "");
    const auto bad = ptest::checkPlan(*map, p, s.foot, plan);
    EXPECT_TRUE(bad.empty()) << "margin " << margin << ": " << bad.front();
  }
}

TEST(StonesScenario, FootholdAdjustmentSolvesIt) {
  // The catalogue's forward primitives are 0.16 and 0.2 m and every stone is 0.22 m ahead of the
  // other foot's: with foothold_adjust the recommended planner finds a plan, which passes the
  // independent checker; most of its landings are adjusted ones (off the catalogue's lattice).
  const Scenario s = loadScenario(ptest::scenarioPath("stones"));
  const PlanningProblem prob = PlanningProblem::fromScenario(s);
  PlannerParameters p = loadPlannerParameters(WOS_SOURCE_DIR "/data/planner/recommended.yaml");
  ASSERT_EQ(p.adjustment.enabled, 1.0);
  FootstepPlanner planner(p, 1);
  ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(planner.solve(solutionFound() || iterationBudget(100000)),
            PlannerStatus::ExactSolution);
  EXPECT_GT(planner.statistics().adjusted, 0u);
  const auto plan = planner.bestPlan();
  ASSERT_TRUE(plan);
  const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
  EXPECT_TRUE(bad.empty()) << bad.front();
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  int onStones = 0;
  for (const Footstep& f : plan->footsteps)
    if (f.position.x() > 0.0 && f.position.x() < 2.6) ++onStones;
  EXPECT_GE(onStones, 10);  // it crosses on the stones, 12 columns
}

TEST(StonesScenario, TheSensorBasedPlannerCrossesItOnANoisyMapWithFootholdAdjustment) {
  // The stones as an on-line map shows them (every height off by up to 4 mm): with the paper's
  // parameters the sensor-based planner reaches no goal vertex in 60,000 iterations, with
  // foothold_adjust (the on-line walk's default) it does, and its tree passes validate() (R1 of
  // Sec. 4.3, R2, R3 on the map).
  const Scenario s = loadScenario(ptest::scenarioPath("stones"));
  ElevationMap noisy = buildElevationMap(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(-0.004f, 0.004f);
  for (int ix = 0; ix < noisy.cellsX(); ++ix)
    for (int iy = 0; iy < noisy.cellsY(); ++iy)
      if (const float z = noisy.at({ix, iy}); ElevationMap::isGround(z))
        noisy.set({ix, iy}, z + noise(rng));
  const auto map = std::make_shared<const ElevationMap>(noisy);
  const Stance start = initialStance(s, buildElevationMap(s));
  for (double on : {0.0, 1.0}) {
    PlannerParameters p;
    p.adjustment.enabled = on;
    SensorBasedFootstepPlanner sp(p, {}, 2);
    const PlannerStatus st =
        sp.replan(start, s.goal, map, s.foot, sp.subgoalFound() || iterationBudget(60000));
    EXPECT_EQ(sp.validate(), "");
    if (on == 0.0) {
      EXPECT_NE(st, PlannerStatus::ExactSolution);
      EXPECT_EQ(sp.expander().statistics().adjusted, 0u);
      continue;
    }
    ASSERT_EQ(st, PlannerStatus::ExactSolution) << sp.statistics().iterations << " iterations";
    EXPECT_GT(sp.expander().statistics().adjusted, 0u);
    ASSERT_TRUE(sp.plan());
    EXPECT_TRUE(s.goal.contains(sp.plan()->footsteps.back().xy()));
  }
}

}  // namespace
}  // namespace wos::planning
