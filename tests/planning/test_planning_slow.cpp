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

TEST(Scenarios, SpaciousIsSolvedEveryTime) {
  for (Criterion c : {Criterion::Steps, Criterion::Height, Criterion::Clearance})
    EXPECT_EQ(runScenario("spacious", c, 60000, 5).successes, 5) << toString(c);
}

TEST(Scenarios, EveryPlanOnEveryScenarioPassesTheChecker) {
  // Success rates are reported (docs/benchmarks.md); here every plan found must be feasible.
  for (const char* name : {"rod", "ditch", "corridor", "maze"})
    runScenario(name, Criterion::Steps, 60000, 3);
}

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
