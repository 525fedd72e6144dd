// Statistical runs on the paper's scenarios (data/scenarios), with iteration budgets so that the
// outcome does not depend on the machine. CTest label "slow".
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "plan_checker.hpp"
#include "test_helpers.hpp"
#include "wos/planning/astar_planner.hpp"
#include "wos/planning/footstep_planner.hpp"

using namespace wos;
using namespace wos::planning;

namespace {

struct Outcome {
  int successes = 0;
  int runs = 0;
  double averageCost = 0.0;  // over the successes
};

// Runs RRT* with seeds 1..runs, checks every returned plan independently.
Outcome runScenario(const std::string& name, Criterion c, std::uint64_t iterations, int runs,
                    PlannerParameters p = {}) {
  const Scenario sc = loadScenario(ptest::scenarioPath(name));
  const PlanningProblem prob = PlanningProblem::fromScenario(sc);
  p.setCriterion(c);
  auto checker = std::make_shared<FeasibilityChecker>(prob.map, p, prob.foot);
  Outcome o;
  double costs = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    FootstepPlanner planner(p, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(planner.setup(prob, checker), PlannerStatus::Ready) << planner.message();
    const PlannerStatus st = planner.solve(iterationBudget(iterations));
    ++o.runs;
    EXPECT_EQ(planner.validate(false), "") << name << " seed " << seed;
    if (st != PlannerStatus::ExactSolution) continue;
    ++o.successes;
    costs += planner.statistics().bestCost;
    const auto plan = planner.bestPlan();
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
    EXPECT_TRUE(bad.empty()) << name << " seed " << seed << ": " << bad.front();
    EXPECT_TRUE(sc.goal.contains(plan->footsteps.back().xy()));
    EXPECT_NEAR(ptest::planCost(*prob.map, p, *plan), planner.statistics().bestCost, 1e-6);
  }
  o.averageCost = o.successes > 0 ? costs / o.successes : 0.0;
  std::cout << name << " " << toString(c) << ": " << o.successes << "/" << o.runs << " at "
            << iterations << " iterations, average cost " << o.averageCost << "\n";
  return o;
}

}  // namespace

// Success rates with the default parameters (docs/planner.md) and iteration budgets, so the runs
// are deterministic and the counts exact; asserted as lower bounds so that an improvement does not
// fail the test, a regression does. The budgets are about what the planner runs in 1 s on the
// benchmark machine (docs/benchmarks.md). The bounds come from a measured campaign over seeds
// 1..20 (steps) and 1..10 (height, clearance): 20/20 and 10/10 everywhere except Corridor (steps
// 15/20, height 9/10, clearance 8/10). To keep CI short the test runs the first 10 (steps) and 3
// (height, clearance) seeds, and for Corridor asserts what those counts imply: at most 5, 1 and 2
// failures among them.
struct Expected {
  const char* scenario;
  int steps, height, clearance;  // successes out of kStepsRuns, kOtherRuns, kOtherRuns
};
constexpr int kStepsRuns = 10, kOtherRuns = 3;
constexpr std::uint64_t kStepsIterations = 40000, kOtherIterations = 40000;
constexpr Expected kExpected[] = {
    {"rod", 10, 3, 3},  {"ditch", 10, 3, 3},    {"corridor", 5, 2, 1},
    {"maze", 10, 3, 3}, {"spacious", 10, 3, 3},
};

class SuccessRate : public ::testing::TestWithParam<Expected> {};

TEST_P(SuccessRate, Steps) {
  const Expected& e = GetParam();
  EXPECT_GE(runScenario(e.scenario, Criterion::Steps, kStepsIterations, kStepsRuns).successes,
            e.steps);
}
TEST_P(SuccessRate, Height) {
  const Expected& e = GetParam();
  EXPECT_GE(runScenario(e.scenario, Criterion::Height, kOtherIterations, kOtherRuns).successes,
            e.height);
}
TEST_P(SuccessRate, Clearance) {
  const Expected& e = GetParam();
  EXPECT_GE(runScenario(e.scenario, Criterion::Clearance, kOtherIterations, kOtherRuns).successes,
            e.clearance);
}
INSTANTIATE_TEST_SUITE_P(Scenarios, SuccessRate, ::testing::ValuesIn(kExpected),
                         [](const auto& p) { return std::string(p.param.scenario); });

// `--params recommended` (data/planner/recommended.yaml) with 30,000 iterations (what it runs in
// about 0.8 s on the benchmark machine): every run of seeds 1..10 finds a plan, and the average
// cost is below the paper's average at 25 s (Table 1). Measured over seeds 1..10: 15.8 / 20.5 /
// 33.6 / 41.1 / 26.9 steps against 16.6 / 30.94 / 49.7 / 58.24 / 36.57.
struct PaperAverage {
  const char* scenario;
  double steps25;  // the paper's average number of steps at 25 s (Table 1)
};
constexpr PaperAverage kPaperSteps[] = {
    {"rod", 16.6}, {"ditch", 30.94}, {"corridor", 49.7}, {"maze", 58.24}, {"spacious", 36.57}};

class RecommendedParameters : public ::testing::TestWithParam<PaperAverage> {};

TEST_P(RecommendedParameters, EveryRunSucceedsAndBeatsThePapersAverageAt25s) {
  const PaperAverage& e = GetParam();
  const PlannerParameters p =
      loadPlannerParameters(std::string(std::getenv("WOS_DATA_DIR") ? std::getenv("WOS_DATA_DIR")
                                                                    : WOS_SOURCE_DIR "/data") +
                            "/planner/recommended.yaml");
  ASSERT_EQ(p.rrt.sampleReachable, 1);
  const Outcome o = runScenario(e.scenario, Criterion::Steps, 30000, 10, p);
  EXPECT_EQ(o.successes, 10);
  EXPECT_LT(o.averageCost, e.steps25);
}
INSTANTIATE_TEST_SUITE_P(Scenarios, RecommendedParameters, ::testing::ValuesIn(kPaperSteps),
                         [](const auto& p) { return std::string(p.param.scenario); });

TEST(Scenarios, WeightedAStarPlansPassTheChecker) {
  for (const char* name : {"rod", "ditch", "corridor", "spacious"}) {
    const Scenario sc = loadScenario(ptest::scenarioPath(name));
    const PlanningProblem prob = PlanningProblem::fromScenario(sc);
    PlannerParameters p;
    p.astar.weight = 5.0;
    AStarFootstepPlanner a(p);
    a.setup(prob);
    ASSERT_EQ(a.solve(iterationBudget(200000)), PlannerStatus::ExactSolution) << name;
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *a.bestPlan());
    EXPECT_TRUE(bad.empty()) << name << ": " << bad.front();
  }
}

// The bounds of the exact A* on a bundled scenario: the least f on its open list (a lower bound
// on the fewest steps over U) never exceeds a plan over U (Table 4's binned A* at w = 5, and the
// exact A* at w = 1.5), and the step bound with R2's reach never exceeds an RRT* plan (whose
// steps need not be primitives).
TEST(Scenarios, ExactAStarLowerBoundsNeverExceedAPlan) {
  const Scenario sc = loadScenario(ptest::scenarioPath("rod"));
  const PlanningProblem prob = PlanningProblem::fromScenario(sc);
  PlannerParameters p;
  AStarFootstepPlanner binned(p);
  ASSERT_EQ(binned.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(binned.solve(iterationBudget(200000)), PlannerStatus::ExactSolution);
  double overU = binned.statistics().bestCost;
  EXPECT_TRUE(ptest::checkPlan(*prob.map, p, prob.foot, *binned.bestPlan()).empty());
  p = ptest::exactStateAStar(p, 1.5);
  AStarFootstepPlanner weighted(p);
  ASSERT_EQ(weighted.setup(prob), PlannerStatus::Ready);
  if (weighted.solve(iterationBudget(100000)) == PlannerStatus::ExactSolution) {
    EXPECT_TRUE(ptest::checkPlan(*prob.map, p, prob.foot, *weighted.bestPlan()).empty());
    overU = std::min(overU, weighted.statistics().bestCost);
  }
  p.astar.weight = 1.0;
  AStarFootstepPlanner exact(p);
  ASSERT_EQ(exact.setup(prob), PlannerStatus::Ready);
  const double root = exact.costLowerBound();
  exact.solve(iterationBudget(30000));
  const double lb = exact.costLowerBound();
  EXPECT_GE(lb, root);
  EXPECT_GT(lb, root) << "the open list's bound should rise above h of the start";
  EXPECT_LE(lb, overU);
  const double any = exact.kinematicLowerBound();
  EXPECT_LE(any, root);  // R2 reaches at least as far as U
  EXPECT_GT(any, 0.0);
  for (std::uint64_t seed : {1, 2, 3}) {
    FootstepPlanner rrt(p, seed);
    rrt.setup(prob);
    if (rrt.solve(iterationBudget(20000)) == PlannerStatus::ExactSolution) {
      EXPECT_LE(any, rrt.statistics().bestCost) << seed;
    }
  }
}
