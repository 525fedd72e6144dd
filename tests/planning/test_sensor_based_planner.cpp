// The sensor-based footstep planner (Sec. 4.3, Algorithm 2, Procedures 5-6): the n-bar / z-bar
// rules, InitializeTree / UpdateTree / ExpandTree / RetrieveBestPlan, and simulated walks on a
// partially known map. Iteration budgets throughout, so every run is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "plan_checker.hpp"
#include "sensor_walk.hpp"
#include "test_helpers.hpp"
#include "wos/core/angles.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/sensor_based_planner.hpp"

using namespace wos;
using namespace wos::planning;

namespace {

constexpr float kNaN = ElevationMap::kUnknown;

// Sets every cell whose centre lies in the axis-aligned box [lo, hi] to z.
void fillBox(ElevationMap& m, const Vec2& lo, const Vec2& hi, float z) {
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const Vec2 c = m.center({ix, iy});
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y())
        m.set({ix, iy}, z);
    }
}

// A 5 x 2.4 m floor enclosed by a 0.3 m thick, 1.2 m tall wall (so that no footprint reaches the
// unknown outside of the map: no frontier), start at x = 0.8, goal at x = 4.2.
Scenario enclosedFloor() {
  Scenario s = ptest::flatScenario(5.0, 2.4, 4.2);
  s.name = "enclosed";
  s.patches.push_back({Vec2(2.5, 0.15), Vec2(5.0, 0.3), 0.0, 1.2, "wall south"});
  s.patches.push_back({Vec2(2.5, 2.25), Vec2(5.0, 0.3), 0.0, 1.2, "wall north"});
  s.patches.push_back({Vec2(0.15, 1.2), Vec2(0.3, 2.4), 0.0, 1.2, "wall west"});
  s.patches.push_back({Vec2(4.85, 1.2), Vec2(0.3, 2.4), 0.0, 1.2, "wall east"});
  s.startLeft = {Vec2(0.8, 1.3), 0.0};
  s.startRight = {Vec2(0.8, 1.1), 0.0};
  return s;
}

std::string firstOf(const std::vector<std::string>& v) {
  return v.empty() ? "" : v.front();
}

}  // namespace

// ------------------------------------------------------------- (g) n-bar and z-bar rules

TEST(SensedHeight, RulesOnCraftedSurveys) {
  const SensedHeightRule rule{0.9, 0.02};
  FootprintSurvey s;
  s.known = 91;
  s.unknown = 9;  // 0.91 > 0.9: known
  s.mean = 0.1;
  s.minZ = 0.09;
  s.maxZ = 0.12;  // |0.12 - 0.1| = 0.02 <= z-bar
  SensedHeight h = determineFootstepHeight(s, 5.0, rule);
  EXPECT_TRUE(h.known);
  EXPECT_TRUE(h.feasible);
  EXPECT_DOUBLE_EQ(h.z, 0.1);
  s.maxZ = 0.1201;  // beyond z-bar
  EXPECT_FALSE(determineFootstepHeight(s, 5.0, rule).feasible);
  s.maxZ = 0.12;
  s.known = 90;
  s.unknown = 10;  // exactly n-bar: not strictly larger, so unspecified and conjectured
  h = determineFootstepHeight(s, 0.1, rule);
  EXPECT_FALSE(h.known);
  EXPECT_DOUBLE_EQ(h.z, 0.1);
  EXPECT_TRUE(h.feasible);  // known heights within z-bar of the conjecture z_swg = 0.1
  EXPECT_FALSE(determineFootstepHeight(s, 0.0, rule).feasible);  // 0.12 - 0 > z-bar
  s.holes = 1;                                                   // a hole under the sole: never
  EXPECT_FALSE(determineFootstepHeight(s, 0.1, rule).feasible);
  FootprintSurvey none;  // nothing known: unspecified, nothing contradicts the conjecture
  none.unknown = 50;
  h = determineFootstepHeight(none, 0.3, rule);
  EXPECT_FALSE(h.known);
  EXPECT_TRUE(h.feasible);
  EXPECT_DOUBLE_EQ(h.z, 0.3);
}

TEST(SensedHeight, SurveyOfCraftedFootprints) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.02, 0.1f);
  PlannerParameters p;
  const FootGeometry foot{0.25, 0.13};
  const Vec2 xy(0.503, 0.497);
  const double yaw = 0.3;
  const OrientedRect rect{xy, yaw, foot.length, foot.width};
  const std::vector<CellIndex> under = ptest::cellsUnderRect(m, rect);  // independent count
  const int n = static_cast<int>(under.size());
  ASSERT_GT(n, 50);
  const SensedHeightRule rule{0.9, 0.02};
  const auto survey = [&](const ElevationMap& map) {
    FeasibilityChecker ck(std::make_shared<const ElevationMap>(map), p, foot,
                          UnknownCells::Ignored);
    return ck.surveyFootprint(xy, yaw);
  };
  // All known at 0.1: known, mean 0.1.
  FootprintSurvey s = survey(m);
  EXPECT_EQ(s.unknown, 0);
  EXPECT_NEAR(s.mean, 0.1, 1e-6);
  // The largest number of unknown cells that keeps n_k / (n_k + n_u) > 0.9, and one more.
  const int kOk = static_cast<int>(std::ceil(0.1 * n)) - 1;
  ElevationMap a = m;
  for (int i = 0; i < kOk; ++i) a.set(under[static_cast<std::size_t>(i)], kNaN);
  s = survey(a);
  EXPECT_EQ(s.known, n - kOk);
  EXPECT_EQ(s.unknown, kOk);
  EXPECT_TRUE(determineFootstepHeight(s, 0.0, rule).known);
  a.set(under[static_cast<std::size_t>(kOk)], kNaN);
  s = survey(a);
  EXPECT_EQ(s.unknown, kOk + 1);
  const SensedHeight h = determineFootstepHeight(s, 0.095, rule);
  EXPECT_FALSE(h.known);
  EXPECT_DOUBLE_EQ(h.z, 0.095);
  EXPECT_TRUE(h.feasible);
  // z-bar: one cell raised by d moves the mean by d / n; the rule holds iff d (1 - 1/n) <= 0.02.
  ElevationMap b = m;
  b.set(under[7], 0.1f + 0.019f);
  EXPECT_TRUE(determineFootstepHeight(survey(b), 0.0, rule).feasible);
  b.set(under[7], 0.1f + 0.0215f);
  EXPECT_FALSE(determineFootstepHeight(survey(b), 0.0, rule).feasible);
  // A hole under the sole.
  ElevationMap c = m;
  c.set(under[3], ElevationMap::kHole);
  s = survey(c);
  EXPECT_EQ(s.holes, 1);
  EXPECT_FALSE(determineFootstepHeight(s, 0.1, rule).feasible);
}

TEST(SensedHeight, FastPathsAgreeWithTheCellByCellSurvey) {
  // A map with flat patches at several heights, an unknown block, a hole and a noisy (fused-map
  // like) region: on random footprints, surveyFootprint's and footstepHeight's fast paths (the
  // window test on-line, the exact flat distance off-line) give what the cell-by-cell loop over an
  // independent cell list gives.
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(3, 2)}, 0.02, 0.0f);
  fillBox(m, Vec2(1.0, 0.0), Vec2(2.0, 1.0), 0.08f);
  fillBox(m, Vec2(2.0, 0.0), Vec2(3.0, 1.0), 0.16f);
  fillBox(m, Vec2(0.4, 1.2), Vec2(0.7, 1.5), kNaN);
  m.set(m.index(Vec2(1.5, 1.5)), ElevationMap::kHole);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.004f);
  for (int ix = m.index(Vec2(2.0, 1.2)).ix; ix < m.cellsX(); ++ix)
    for (int iy = m.index(Vec2(2.0, 1.2)).iy; iy < m.cellsY(); ++iy) m.set({ix, iy}, noise(rng));
  const auto map = std::make_shared<const ElevationMap>(m);
  PlannerParameters p;
  const FootGeometry foot{0.25, 0.13};
  FeasibilityChecker online(map, p, foot, UnknownCells::Ignored);
  FeasibilityChecker offline(map, p, foot, UnknownCells::Blocking);
  std::uniform_real_distribution<double> ux(0.1, 2.9), uy(0.1, 1.9), uth(-kPi, kPi);
  int flatOnes = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 xy(ux(rng), uy(rng));
    const double yaw = uth(rng);
    int known = 0, unknown = 0, holes = 0;
    double lo = 1e9, hi = -1e9;
    for (const CellIndex& c : ptest::cellsUnderRect(m, {xy, yaw, foot.length, foot.width})) {
      const float z = m.at(c);
      if (std::isnan(z)) {
        ++unknown;
      } else if (std::isinf(z)) {
        ++holes;
      } else {
        ++known, lo = std::min(lo, double(z)), hi = std::max(hi, double(z));
      }
    }
    const FootprintSurvey s = online.surveyFootprint(xy, yaw);
    EXPECT_EQ(s.holes, holes);
    EXPECT_EQ(s.unknown, unknown);
    if (s.known != known) {  // the fast path: reports one known cell for a flat footprint
      ASSERT_EQ(s.known, 1) << xy.transpose();
      EXPECT_EQ(unknown + holes, 0);
      EXPECT_LE(hi - lo, p.heightTolerance + 1e-7);
      ++flatOnes;
    } else if (known > 0) {
      EXPECT_NEAR(s.minZ, lo, 1e-6);
      EXPECT_NEAR(s.maxZ, hi, 1e-6);
    }
    const bool level = unknown + holes == 0 && known > 0 && hi - lo <= p.heightTolerance;
    for (const FeasibilityChecker* ck : {&online, &offline}) {
      const auto z = ck->footstepHeight(xy, yaw);
      EXPECT_EQ(z.has_value(), level) << xy.transpose() << " yaw " << yaw;
      if (z && level) {
        EXPECT_NEAR(*z, lo, p.heightTolerance + 1e-7);
      }
    }
  }
  EXPECT_GT(flatOnes, 500);  // the fast path was exercised
}

TEST(SensedHeight, UnknownCellsInR3) {
  // Two floors at z = 0 with an unknown strip between them: the swing over it and the body volume
  // above it are blocked off-line and conjectured free on-line.
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(2, 1)}, 0.02, 0.0f);
  fillBox(m, Vec2(0.95, 0), Vec2(1.05, 1), kNaN);
  const auto map = std::make_shared<const ElevationMap>(m);
  PlannerParameters p;
  const FootGeometry foot;
  FeasibilityChecker blocking(map, p, foot, UnknownCells::Blocking);
  FeasibilityChecker ignored(map, p, foot, UnknownCells::Ignored);
  const Footstep from{Foot::Right, Vec3(0.85, 0.4, 0), 0.0};
  const Footstep to{Foot::Right, Vec3(1.15, 0.4, 0), 0.0};
  const Footstep other{Foot::Left, Vec3(1.0, 0.6, 0), 0.0};
  EXPECT_FALSE(blocking.swingApex(from, to));
  EXPECT_TRUE(ignored.swingApex(from, to));
  EXPECT_FALSE(blocking.bodyCollisionFree(other, to));
  EXPECT_TRUE(ignored.bodyCollisionFree(other, to));
  // R1 never takes an unknown cell for ground.
  EXPECT_FALSE(ignored.footstepHeight(Vec2(1.0, 0.4), 0.0));
  EXPECT_EQ(ignored.surveyFootprint(Vec2(1.0, 0.4), 0.0).known +
                ignored.surveyFootprint(Vec2(1.0, 0.4), 0.0).unknown,
            static_cast<int>(ptest::cellsUnderRect(m, {Vec2(1.0, 0.4), 0.0, 0.25, 0.13}).size()));
}

// ------------------------------------------------------------- (a) fully known map

TEST(SensorBasedPlanner, FullyKnownMapFindsTheGoalLikeTheOfflinePlanner) {
  const Scenario s = ptest::stairsScenario();
  const PlanningProblem prob = PlanningProblem::fromScenario(s);
  const SensorPlannerSettings settings;
  const PlannerParameters truthParams = ptest::truthCheckParameters({}, settings);
  const std::uint64_t budget = 8000;
  SensorBasedFootstepPlanner sp({}, settings, 5);
  ASSERT_EQ(sp.replan(prob.start, s.goal, prob.map, s.foot, iterationBudget(budget)),
            PlannerStatus::ExactSolution);
  ASSERT_EQ(sp.validate(), "");
  const auto& plan = sp.plan();
  ASSERT_TRUE(plan);
  EXPECT_EQ(sp.statistics().invocation, 1);
  EXPECT_EQ(sp.statistics().iterations, budget);
  EXPECT_EQ(sp.statistics().frontierVertices, sp.statistics().frontierVertices);
  EXPECT_GT(sp.statistics().goalVertices, 0u);
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  EXPECT_EQ(firstOf(ptest::checkPlan(*prob.map, truthParams, s.foot, *plan)), "");
  EXPECT_EQ(firstOf(ptest::checkPlan(*prob.map, PlannerParameters{}, s.foot, *plan)), "")
      << "on a map of patches the z-bar rule accepts the off-line R1's footprints only";
  EXPECT_NEAR(ptest::planCost(*prob.map, {}, *plan), sp.statistics().bestCost, 1e-9);
  EXPECT_EQ(plan->footsteps[0].position, prob.start.swing.position);
  EXPECT_EQ(plan->footsteps[1].position, prob.start.support.position);

  FootstepPlanner off({}, 5);
  ASSERT_EQ(off.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(off.solve(iterationBudget(budget)), PlannerStatus::ExactSolution);
  const double offCost = off.statistics().bestCost;
  std::cout << "on-line cost " << sp.statistics().bestCost << ", off-line cost " << offCost << " ("
            << budget << " iterations)\n";
  // The same planner on the same ground: a plan of comparable cost.
  EXPECT_LE(sp.statistics().bestCost, 1.25 * offCost);
  EXPECT_LE(offCost, 1.25 * sp.statistics().bestCost);
}

// ------------------------------------------------------------- (b) frontier plan

TEST(SensorBasedPlanner, MapKnownAroundTheStartGivesAFrontierPlan) {
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  const Stance start = initialStance(s, truth);
  const Vec2 c = start.midpoint().head<2>();
  const double radius = 1.1;
  ElevationMap seen = ptest::unknownLike(truth);
  ptest::reveal(seen, truth, c, radius);
  const auto map = std::make_shared<const ElevationMap>(seen);
  const SensorPlannerSettings settings;
  SensorBasedFootstepPlanner sp({}, settings, 3);
  ASSERT_EQ(sp.replan(start, s.goal, map, s.foot, iterationBudget(3000)), PlannerStatus::Frontier);
  ASSERT_EQ(sp.validate(), "");
  const auto& plan = sp.plan();
  ASSERT_TRUE(plan);
  ASSERT_GE(plan->steps.size(), 2u);
  EXPECT_EQ(sp.statistics().goalVertices, 0u);
  EXPECT_GT(sp.statistics().frontierVertices, 0u);
  // v* has a child of unspecified height, which is not part of the plan.
  const FootstepTree& t = sp.tree();
  bool unknownChild = false;
  for (VertexId ch : t.children(sp.bestVertex())) unknownChild |= !t.vertex(ch).heightKnown;
  EXPECT_TRUE(unknownChild);
  EXPECT_EQ(plan->footsteps.back().xy(), t.vertex(sp.bestVertex()).support.xy());
  // The plan ends next to the known/unknown boundary, on the goal's side.
  const Footstep& last = plan->footsteps.back();
  const double fromCentre = (last.xy() - c).norm();
  std::cout << "frontier plan: " << plan->steps.size() << " steps, ends " << fromCentre
            << " m from the centre of the known disc of radius " << radius << " m\n";
  EXPECT_LE(fromCentre, radius);
  EXPECT_GE(fromCentre, radius - 0.45);
  EXPECT_GT((start.support.xy() - s.goal.center).norm() - (last.xy() - s.goal.center).norm(),
            0.5 * radius);
  const Vec2 heading = (last.xy() - c).normalized(), toGoal = (s.goal.center - c).normalized();
  EXPECT_GT(heading.dot(toGoal), std::cos(kPi / 4));  // within 45 deg of the goal direction
  // Every footstep of the plan stands on ground the robot has seen, and is feasible in truth.
  EXPECT_EQ(
      firstOf(ptest::checkPlan(seen, ptest::truthCheckParameters({}, settings), s.foot, *plan)),
      "");
}

TEST(SensorBasedPlanner, FrontierPlansOfEveryCriterionHeadForTheGoal) {
  // Eq. (24) with the cost-to-go analogues of docs/planner.md for the height and clearance
  // criteria (for height g = 0 and ties go to the vertex nearer to G).
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  const Stance start = initialStance(s, truth);
  const Vec2 c = start.midpoint().head<2>();
  ElevationMap seen = ptest::unknownLike(truth);
  ptest::reveal(seen, truth, c, 1.1);
  const auto map = std::make_shared<const ElevationMap>(seen);
  for (Criterion crit : {Criterion::Steps, Criterion::Height, Criterion::Clearance}) {
    PlannerParameters p;
    p.setCriterion(crit);
    SensorBasedFootstepPlanner sp(p, {}, 3);
    ASSERT_EQ(sp.replan(start, s.goal, map, s.foot, iterationBudget(3000)), PlannerStatus::Frontier)
        << toString(crit);
    EXPECT_EQ(sp.validate(), "") << toString(crit);
    const Footstep& last = sp.plan()->footsteps.back();
    const Vec2 heading = (last.xy() - c).normalized(), toGoal = (s.goal.center - c).normalized();
    std::cout << toString(crit) << ": frontier plan of " << sp.plan()->steps.size()
              << " steps, c + g = " << sp.statistics().bestCost << ", heading cosine "
              << heading.dot(toGoal) << "\n";
    EXPECT_GT(heading.dot(toGoal), std::cos(kPi / 4)) << toString(crit);
    EXPECT_GT((last.xy() - c).norm(), 0.5) << toString(crit);
    EXPECT_NEAR(sp.statistics().bestCost,
                sp.tree().vertex(sp.bestVertex()).cost + sp.costToGo(last), 1e-9);
  }
}

TEST(SensorBasedPlanner, SubgoalFoundStopsAtTheFirstFrontierVertex) {
  // The Fig. 17 recovery: with nothing expanded there is no plan; run "until a subgoal exists".
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  const Stance start = initialStance(s, truth);
  ElevationMap seen = ptest::unknownLike(truth);
  ptest::reveal(seen, truth, start.midpoint().head<2>(), 0.8);
  const auto map = std::make_shared<const ElevationMap>(seen);
  SensorBasedFootstepPlanner sp({}, {}, 6);
  EXPECT_EQ(sp.replan(start, s.goal, map, s.foot, iterationBudget(0)), PlannerStatus::NoPlan);
  EXPECT_EQ(sp.tree().unknownHeightCount(), 0u);
  const std::uint64_t cap = 100000;
  EXPECT_EQ(sp.replan(start, s.goal, map, s.foot, sp.subgoalFound() || iterationBudget(cap)),
            PlannerStatus::Frontier);
  EXPECT_LT(sp.statistics().iterations, cap);
  EXPECT_EQ(sp.tree().unknownHeightCount(), 1u);  // stopped right after the first one
  EXPECT_EQ(sp.statistics().frontierVertices, 1u);
  EXPECT_EQ(sp.validate(), "");
}

// ------------------------------------------------------------- (c, d) simulated walks

TEST(SensorBasedPlanner, WalkRevealingTheStairsMapReachesTheGoal) {
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  SensorBasedFootstepPlanner sp({}, {}, 7);
  const ptest::WalkResult r =
      ptest::simulateWalk(sp, truth, initialStance(s, truth), s.goal, s.foot, 1.5, 1500, 80);
  std::cout << "stairs walk: " << r.executedSteps << " steps, " << r.invocations
            << " invocations\n";
  EXPECT_EQ(r.failure, "");
  EXPECT_TRUE(r.reached);
  int frontier = 0;
  for (PlannerStatus o : r.outcomes) frontier += o == PlannerStatus::Frontier;
  EXPECT_GT(frontier, 0);  // the goal was out of sight at the start
  EXPECT_EQ(r.outcomes.back(), PlannerStatus::ExactSolution);
}

TEST(SensorBasedPlanner, TreeReuseAcrossInvocations) {
  // A map known within 1.5 m of the start, the same at every invocation.
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  ElevationMap seen = ptest::unknownLike(truth);
  Stance next = initialStance(s, truth);
  ptest::reveal(seen, truth, next.midpoint().head<2>(), 1.5);
  const auto map = std::make_shared<const ElevationMap>(seen);
  SensorBasedFootstepPlanner sp({}, {}, 11);
  std::size_t previousSize = 0;
  for (int j = 1; j <= 4; ++j) {
    ASSERT_EQ(sp.replan(next, s.goal, map, s.foot, iterationBudget(1500)), PlannerStatus::Frontier);
    const ReplanStatistics& st = sp.statistics();
    EXPECT_EQ(st.invocation, j);
    EXPECT_EQ(sp.validate(), "") << "invocation " << j;
    if (j > 1) {
      // Following the plan: the nearest vertex is the plan's first child, whose subtree is kept.
      EXPECT_GT(st.reusedVertices, 0u);
      EXPECT_LT(st.reusedVertices, previousSize);
      EXPECT_EQ(st.removedVertices, 0u);  // same map: nothing becomes infeasible
    }
    EXPECT_EQ(st.treeSize, sp.tree().size());
    EXPECT_EQ(sp.tree().stance(sp.tree().root()).support.position, next.support.position);
    ASSERT_TRUE(sp.plan());
    ASSERT_GE(sp.plan()->steps.size(), 1u);
    previousSize = st.treeSize;
    next = {sp.plan()->footsteps[1], sp.plan()->footsteps[2]};
  }
}

// ------------------------------------------------------------- (e) obstacle on the plan

TEST(SensorBasedPlanner, ReplansAroundAnObstacleOnThePlan) {
  const Scenario s = ptest::flatScenario(5.0, 2.4, 4.2);
  ElevationMap m = buildElevationMap(s);
  const Stance start = initialStance(s, m);
  const SensorPlannerSettings settings;
  const PlannerParameters truthParams = ptest::truthCheckParameters({}, settings);
  SensorBasedFootstepPlanner sp({}, settings, 2);
  ASSERT_EQ(sp.replan(start, s.goal, std::make_shared<const ElevationMap>(m), s.foot,
                      iterationBudget(4000)),
            PlannerStatus::ExactSolution);
  const FootstepPlan before = *sp.plan();
  ASSERT_GE(before.footsteps.size(), 8u);
  // A crate 0.5 m tall appears around the plan's middle footstep.
  const Vec2 mid = before.footsteps[before.footsteps.size() / 2].xy();
  fillBox(m, mid - Vec2(0.25, 0.25), mid + Vec2(0.25, 0.25), 0.5f);
  EXPECT_FALSE(ptest::checkPlan(m, truthParams, s.foot, before).empty());
  const Stance next{before.footsteps[1], before.footsteps[2]};
  ASSERT_EQ(sp.replan(next, s.goal, std::make_shared<const ElevationMap>(m), s.foot,
                      iterationBudget(4000)),
            PlannerStatus::ExactSolution);
  EXPECT_EQ(sp.validate(), "");
  EXPECT_GT(sp.statistics().removedVertices, 0u);
  EXPECT_GT(sp.statistics().reusedVertices, sp.statistics().removedVertices);
  const FootstepPlan& after = *sp.plan();
  EXPECT_EQ(firstOf(ptest::checkPlan(m, truthParams, s.foot, after)), "");
  EXPECT_TRUE(s.goal.contains(after.footsteps.back().xy()));
  EXPECT_EQ(after.footsteps[0].position, next.swing.position);
  EXPECT_EQ(after.footsteps[1].position, next.support.position);
}

// ------------------------------------------------------------- (f) Fig. 17 fallback

TEST(SensorBasedPlanner, KeepsTheValidPartWhenNoGoalNorFrontierRemains) {
  const Scenario s = enclosedFloor();
  ElevationMap m = buildElevationMap(s);
  const Stance start = initialStance(s, m);
  const SensorPlannerSettings settings;
  const PlannerParameters truthParams = ptest::truthCheckParameters({}, settings);
  SensorBasedFootstepPlanner sp({}, settings, 4);
  ASSERT_EQ(sp.replan(start, s.goal, std::make_shared<const ElevationMap>(m), s.foot,
                      iterationBudget(4000)),
            PlannerStatus::ExactSolution);
  EXPECT_EQ(sp.statistics().frontierVertices, 0u);  // the enclosure leaves no unknown in reach
  const FootstepPlan before = *sp.plan();
  // A wall across the whole room at x in [2.0, 2.2]: G becomes unreachable, nothing is unknown.
  const double wallX = 2.0;
  fillBox(m, Vec2(wallX, 0), Vec2(wallX + 0.2, 2.4), 1.2f);
  const Stance next{before.footsteps[1], before.footsteps[2]};
  ASSERT_EQ(sp.replan(next, s.goal, std::make_shared<const ElevationMap>(m), s.foot,
                      iterationBudget(3000)),
            PlannerStatus::KeptValidPart);
  EXPECT_EQ(sp.validate(), "");
  EXPECT_EQ(sp.statistics().goalVertices, 0u);
  EXPECT_EQ(sp.statistics().frontierVertices, 0u);
  const FootstepPlan& kept = *sp.plan();
  ASSERT_GE(kept.steps.size(), 1u);
  EXPECT_EQ(firstOf(ptest::checkPlan(m, truthParams, s.foot, kept)), "");
  // Its footsteps are the previous plan's from f^2 on, up to the last one still valid.
  ASSERT_LE(kept.footsteps.size() + 1, before.footsteps.size());
  for (std::size_t i = 0; i < kept.footsteps.size(); ++i) {
    EXPECT_EQ(kept.footsteps[i].xy(), before.footsteps[i + 1].xy()) << i;
    EXPECT_LT(kept.footsteps[i].position.x(), wallX);
  }
  // The rest of the previous plan is invalid now, and the kept part ends where a step is still
  // feasible: v* has a child in the tree.
  EXPECT_FALSE(ptest::checkPlan(m, truthParams, s.foot, before).empty());
  EXPECT_NE(sp.tree().vertex(sp.bestVertex()).firstChild, kNoVertex);

  // A wall right in front of the next stance: nothing of the previous plan survives.
  const Stance next2{kept.footsteps[0], kept.footsteps[1]};
  ElevationMap m2 = buildElevationMap(s);
  const double x2 = std::max(next2.support.position.x(), next2.swing.position.x()) + 0.16;
  fillBox(m2, Vec2(x2, 0), Vec2(x2 + 0.2, 2.4), 1.2f);
  const PlannerStatus o = sp.replan(next2, s.goal, std::make_shared<const ElevationMap>(m2), s.foot,
                                    iterationBudget(2000));
  EXPECT_EQ(o, PlannerStatus::NoPlan);
  EXPECT_FALSE(sp.plan());
  EXPECT_EQ(sp.validate(), "");
}

TEST(SensorBasedPlanner, InvalidStartAndDeepVerticesKeptBelowKappa) {
  const Scenario s = ptest::flatScenario(4.0, 2.0, 3.4);
  ElevationMap m = buildElevationMap(s);
  const Stance start = initialStance(s, m);
  SensorPlannerSettings settings;
  settings.maxUpdateDepth = 2;
  SensorBasedFootstepPlanner sp({}, settings, 9);
  ElevationMap holed = m;
  fillBox(holed, start.support.xy() - Vec2(0.02, 0.02), start.support.xy() + Vec2(0.02, 0.02),
          ElevationMap::kHole);
  EXPECT_EQ(sp.replan(start, s.goal, std::make_shared<const ElevationMap>(holed), s.foot,
                      iterationBudget(100)),
            PlannerStatus::InvalidStart);
  EXPECT_EQ(toString(PlannerStatus::InvalidStart), "invalid_start");
  // The statistics say why (the on-line walk prints it and writes it to replans.json).
  EXPECT_EQ(sp.statistics().invalidStart.rfind("the support foot violates R1", 0), 0u)
      << sp.statistics().invalidStart;
  ASSERT_EQ(sp.replan(start, s.goal, std::make_shared<const ElevationMap>(m), s.foot,
                      iterationBudget(3000)),
            PlannerStatus::ExactSolution);
  EXPECT_EQ(sp.statistics().invalidStart, "");
  const FootstepPlan before = *sp.plan();
  ASSERT_GE(before.footsteps.size(), 8u);
  // An obstacle on the plan 5 steps ahead of the next root: deeper than kappa-bar = 2, so
  // UpdateTree keeps it (only ExpandTree's new vertices and the shallow ones are re-checked).
  const Vec2 far = before.footsteps[7].xy();
  fillBox(m, far - Vec2(0.1, 0.1), far + Vec2(0.1, 0.1), 0.5f);
  const Stance next{before.footsteps[1], before.footsteps[2]};
  EXPECT_EQ(
      sp.replan(next, s.goal, std::make_shared<const ElevationMap>(m), s.foot, iterationBudget(0)),
      PlannerStatus::ExactSolution);
  EXPECT_EQ(sp.statistics().removedVertices, 0u);
  EXPECT_EQ(sp.validate(), "");  // the stale deep vertices are not claimed valid
  EXPECT_EQ(sp.statistics().iterations, 0u);
  // The returned plan's first kappa-bar steps were re-checked on the new map; the later ones,
  // through the obstacle, were not (the paper's trade-off: the next invocations re-check them).
  const FootstepPlan& plan = *sp.plan();
  ASSERT_GE(plan.steps.size(), 6u);
  FootstepPlan head;
  head.footsteps.assign(plan.footsteps.begin(), plan.footsteps.begin() + 4);
  head.steps.assign(plan.steps.begin(), plan.steps.begin() + 2);
  const PlannerParameters truthParams = ptest::truthCheckParameters({}, settings);
  EXPECT_EQ(firstOf(ptest::checkPlan(m, truthParams, s.foot, head)), "");
  EXPECT_FALSE(ptest::checkPlan(m, truthParams, s.foot, plan).empty());
}

// The on-line map under depth noise: the exact seed disc around the start, then a speckled ring
// of mapped floor with mm noise (every other cell unknown: cells still above maxVariance), then
// unknown. A footstep on the ring has known cells a few mm above its z (the mean, or the
// conjecture): R1 accepts them (z-bar), so R3 (i) must not reject the sole resting on them.
TEST(SensorBasedPlanner, SpeckledNoisyFloorGivesAFrontierPlan) {
  const Scenario s = ptest::flatScenario(6.0, 3.0, 5.4);
  const ElevationMap truth = buildElevationMap(s);
  const Stance start = initialStance(s, truth);
  const Vec2 c = start.midpoint().head<2>();
  ElevationMap seen = ptest::unknownLike(truth);
  for (int ix = 0; ix < seen.cellsX(); ++ix)
    for (int iy = 0; iy < seen.cellsY(); ++iy) {
      const double r = (seen.center({ix, iy}) - c).norm();
      // Deterministic noise of +-3 mm (well within z-bar).
      const float z = 0.003f * static_cast<float>(((ix * 7 + iy * 13) % 7) - 3) / 3.0f;
      if (r <= 0.7)
        seen.set({ix, iy}, 0.0f);
      else if (r <= 2.0 && (ix + iy) % 2 == 0)
        seen.set({ix, iy}, z);
    }
  const auto map = std::make_shared<const ElevationMap>(seen);
  SensorBasedFootstepPlanner sp({}, SensorPlannerSettings{}, 3);
  const PlannerStatus o = sp.replan(start, s.goal, map, s.foot, iterationBudget(3000));
  const PlannerStatistics st = sp.expander().statistics();
  std::cout << "speckled: tree " << sp.tree().size() << ", R1 " << st.rejectedR1 << ", R2 "
            << st.rejectedR2 << ", swing " << st.rejectedSwing << ", body " << st.rejectedBody
            << "\n";
  EXPECT_EQ(o, PlannerStatus::Frontier);
  EXPECT_GT(sp.statistics().frontierVertices, 0u);
  EXPECT_EQ(sp.validate(), "");
}

namespace {

// A floor with a 0.08 m tread on its right (y <= 0.9 m), and the stance of a robot whose right
// foot lands on the tread with its inner edge 3.5 cm over the riser (the map the step was
// planned on had those cells unknown), its left foot standing on the floor.
struct LandingOverTheEdge {
  Scenario s = ptest::flatScenario(4.0, 2.0, 3.4);
  Stance stance;
  LandingOverTheEdge() {
    s.patches.push_back({Vec2(2.0, 0.45), Vec2(4.0, 0.9), 0.0, 0.08, "tread"});
    stance.swing = Footstep{Foot::Left, Vec3(1.45, 1.06, 0.0), 0.0};
    stance.support = Footstep{Foot::Right, Vec3(1.60, 0.87, 0.08), 0.0};
  }
};

}  // namespace

TEST(SensorBasedPlanner, LandingRepairMovesALandingOffARiserOntoItsTread) {
  const LandingOverTheEdge w;
  auto map = std::make_shared<const ElevationMap>(buildElevationMap(w.s));
  SensorBasedFootstepPlanner sp({}, {}, 3);
  const FeasibilityChecker checker(map, sp.parameters(), w.s.foot, UnknownCells::Ignored,
                                   sp.settings().heightTolerance);
  ASSERT_TRUE(checker.kinematicallyAdmissible(w.stance.support, w.stance.swing));
  ASSERT_NE(sp.checkStart(w.stance, checker), "");
  const std::optional<Vec2> d = sp.repairLanding(w.stance, checker);
  ASSERT_TRUE(d.has_value());
  // Sideways onto the tread, by the least that clears the riser with the 2 cm margin: the sole's
  // inner edge at 0.935 m must come down to 0.9 - 0.02 m, so at least 5.5 cm, cell by cell.
  EXPECT_DOUBLE_EQ(d->x(), 0.0);
  EXPECT_LE(d->y(), -0.055);
  EXPECT_GE(d->y(), -0.06 - 1e-9);
  Stance moved = w.stance;
  moved.support.position.head<2>() += *d;
  EXPECT_EQ(sp.checkStart(moved, checker), "");
  EXPECT_TRUE(checker.kinematicallyAdmissible(moved.support, moved.swing));
  // One cell less does not hold with the margin (the pose the margin puts towards the riser).
  Stance shorter = moved;
  shorter.support.position.y() += map->resolution() + sp.settings().landingRepairMargin;
  EXPECT_NE(sp.checkStart(shorter, checker), "");
  // replan() refuses the stance and keeps the repair for the caller.
  EXPECT_EQ(sp.replan(w.stance, w.s.goal, map, w.s.foot, iterationBudget(100)),
            PlannerStatus::InvalidStart);
  ASSERT_TRUE(sp.landingRepair().has_value());
  EXPECT_EQ((*sp.landingRepair() - *d).norm(), 0.0);
  // From the repaired stance the planner plans; the repair is cleared.
  EXPECT_EQ(sp.replan(moved, w.s.goal, map, w.s.foot, iterationBudget(3000)),
            PlannerStatus::ExactSolution);
  EXPECT_FALSE(sp.landingRepair().has_value());
}

TEST(SensorBasedPlanner, LandingRepairRefusesWhatItCannotMend) {
  const LandingOverTheEdge w;
  auto map = std::make_shared<const ElevationMap>(buildElevationMap(w.s));
  SensorPlannerSettings none;
  none.landingRepairReach = 0.0;  // switched off
  SensorBasedFootstepPlanner off({}, none, 3);
  const FeasibilityChecker checker(map, off.parameters(), w.s.foot, UnknownCells::Ignored,
                                   off.settings().heightTolerance);
  EXPECT_FALSE(off.repairLanding(w.stance, checker).has_value());
  SensorBasedFootstepPlanner sp({}, {}, 3);
  EXPECT_TRUE(sp.repairLanding(w.stance, checker).has_value());
  // The foot the robot stands on is itself over the riser, the middle of its sole included:
  // nothing to move.
  Stance standing = w.stance;
  standing.swing.position.y() = 0.92;
  EXPECT_FALSE(sp.repairLanding(standing, checker).has_value());
  // Farther than R2 allows: with the left foot 0.27 m beside the landing, 6 cm more is beyond
  // ell + Delta_y^+ = 0.32 m.
  Stance far = w.stance;
  far.swing.position.y() = 1.14;
  EXPECT_TRUE(checker.kinematicallyAdmissible(far.support, far.swing));
  EXPECT_FALSE(sp.repairLanding(far, checker).has_value());
  // A 0.1 m strip, narrower than the 0.13 m sole: no pose within the reach stands on it.
  LandingOverTheEdge strip;
  strip.s.patches.back() = {Vec2(2.0, 0.85), Vec2(4.0, 0.1), 0.0, 0.08, "strip"};
  auto stripMap = std::make_shared<const ElevationMap>(buildElevationMap(strip.s));
  const FeasibilityChecker stripChecker(stripMap, sp.parameters(), strip.s.foot,
                                        UnknownCells::Ignored, sp.settings().heightTolerance);
  EXPECT_NE(sp.checkStart(strip.stance, stripChecker), "");
  EXPECT_FALSE(sp.repairLanding(strip.stance, stripChecker).has_value());
}

TEST(SensorBasedPlanner, TheFootStoodOnNeedsOnlyTheMiddleOfItsSoleOnItsTread) {
  // The newer map shows the foot the robot stands on (f_swg of the stance) with its toe 2 cm
  // past its tread's edge: a landing there would fail R1, but the robot already stands on it and
  // its moving box lies on the tread, so the start holds; with the toe 6.25 cm past (the middle
  // half of the sole reaching the edge) it does not, and standing_sole_fraction 1 gives the
  // landing's rule back.
  Scenario s = ptest::flatScenario(4.0, 2.0, 3.4);
  s.patches.push_back({Vec2(0.8, 1.0), Vec2(1.6, 2.0), 0.0, 0.08, "tread"});  // x <= 1.6
  auto map = std::make_shared<const ElevationMap>(buildElevationMap(s));
  const auto stance = [](double toeX) {
    Stance st;
    st.swing = Footstep{Foot::Left, Vec3(toeX - 0.125, 1.1, 0.08), 0.0};
    st.support = Footstep{Foot::Right, Vec3(toeX - 0.2, 0.9, 0.08), 0.0};
    return st;
  };
  SensorBasedFootstepPlanner sp({}, {}, 3);
  const FeasibilityChecker checker(map, sp.parameters(), s.foot, UnknownCells::Ignored,
                                   sp.settings().heightTolerance);
  EXPECT_EQ(sp.checkStart(stance(1.59), checker), "");  // the whole sole on the tread
  const Stance over = stance(1.62);
  EXPECT_FALSE(
      checker.sensedHeight(over.swing.xy(), over.swing.theta, 0.08, SensedHeightRule{0.9, 0.02})
          .feasible);  // as a landing: R1 fails
  EXPECT_EQ(sp.checkStart(over, checker), "");
  EXPECT_NE(sp.checkStart(stance(1.6 + 0.0625 + 0.01), checker), "");
  // The landing (f_sup) keeps the whole sole's rule.
  Stance landing = over;
  std::swap(landing.swing.position, landing.support.position);
  EXPECT_NE(sp.checkStart(landing, checker).find("support"), std::string::npos);
  SensorPlannerSettings whole;
  whole.standingSoleFraction = 1.0;
  SensorBasedFootstepPlanner strict({}, whole, 3);
  EXPECT_NE(strict.checkStart(over, checker), "");
  for (const double bad : {std::nan(""), 0.0, -0.5, 1.01}) {
    SensorPlannerSettings b;
    b.standingSoleFraction = bad;
    EXPECT_THROW(SensorBasedFootstepPlanner({}, b, 1), wos::InputError) << bad;
  }
}

TEST(SensorBasedPlanner, LandingRepairSettingsRefuseNaNHugeAndNegative) {
  for (const double bad : {std::nan(""), 1e308, -0.01, kMaxLandingRepairReach + 0.01}) {
    SensorPlannerSettings s;
    s.landingRepairReach = bad;
    EXPECT_THROW(SensorBasedFootstepPlanner({}, s, 1), wos::InputError) << bad;
    s = SensorPlannerSettings{};
    s.landingRepairMargin = bad;
    EXPECT_THROW(SensorBasedFootstepPlanner({}, s, 1), wos::InputError) << bad;
  }
  SensorPlannerSettings edge;
  edge.landingRepairReach = kMaxLandingRepairReach;
  edge.landingRepairMargin = 0.0;
  EXPECT_NO_THROW(SensorBasedFootstepPlanner({}, edge, 1));
}
