// Statistical runs on the paper's scenarios (data/scenarios), with iteration budgets so that the
// outcome does not depend on the machine. CTest label "slow".
#include <gtest/gtest.h>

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
};

// Runs RRT* with seeds 1..runs, checks every returned plan independently.
Outcome runScenario(const std::string& name, Criterion c, std::uint64_t iterations, int runs) {
  const Scenario sc = loadScenario(ptest::scenarioPath(name));
  const PlanningProblem prob = PlanningProblem::fromScenario(sc);
  PlannerParameters p;
  p.setCriterion(c);
  auto checker = std::make_shared<FeasibilityChecker>(prob.map, p, prob.foot);
  Outcome o;
  for (int seed = 1; seed <= runs; ++seed) {
    FootstepPlanner planner(p, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(planner.setup(prob, checker), PlannerStatus::Timeout) << planner.message();
    const PlannerStatus st = planner.solve(iterationBudget(iterations));
    ++o.runs;
    EXPECT_EQ(planner.validate(false), "") << name << " seed " << seed;
    if (st != PlannerStatus::ExactSolution) continue;
    ++o.successes;
    const auto plan = planner.bestPlan();
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
    EXPECT_TRUE(bad.empty()) << name << " seed " << seed << ": " << bad.front();
    EXPECT_TRUE(sc.goal.contains(plan->footsteps.back().xy()));
    EXPECT_NEAR(ptest::planCost(*prob.map, p, *plan), planner.statistics().bestCost, 1e-6);
  }
  std::cout << name << " " << toString(c) << ": " << o.successes << "/" << o.runs << " at "
            << iterations << " iterations\n";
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

TEST(Scenarios, WeightedAStarPlansPassTheChecker) {
  for (const char* name : {"rod", "ditch", "corridor", "spacious"}) {
    const Scenario sc = loadScenario(ptest::scenarioPath(name));
    const PlanningProblem prob = PlanningProblem::fromScenario(sc);
    PlannerParameters p;
    p.astarWeight = 5.0;
    AStarFootstepPlanner a(p);
    a.setup(prob);
    ASSERT_EQ(a.solve(iterationBudget(200000)), PlannerStatus::ExactSolution) << name;
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *a.bestPlan());
    EXPECT_TRUE(bad.empty()) << name << ": " << bad.front();
  }
}
