// Simulated on-line walks of the sensor-based planner (Sec. 4.3) on the paper's scenarios: the
// robot sees the ground truth within a radius of its stance, takes step 1 of every plan and
// replans. Iteration budgets, so the runs are deterministic. CTest label "slow".
#include <gtest/gtest.h>

#include "sensor_walk.hpp"
#include "test_helpers.hpp"

using namespace wos;
using namespace wos::planning;

namespace {

ptest::WalkResult walkScenario(const std::string& name, std::uint64_t seed, double radius,
                               std::uint64_t iterations, int maxInvocations) {
  const Scenario sc = loadScenario(ptest::scenarioPath(name));
  const ElevationMap truth = buildElevationMap(sc);
  SensorBasedFootstepPlanner sp({}, {}, seed);
  const ptest::WalkResult r = ptest::simulateWalk(sp, truth, initialStance(sc, truth), sc.goal,
                                                  sc.foot, radius, iterations, maxInvocations);
  int counts[5] = {0, 0, 0, 0, 0};
  for (PlannerStatus o : r.outcomes) ++counts[static_cast<int>(o)];
  std::cout << name << " seed " << seed << ": " << (r.reached ? "reached" : "not reached")
            << " after " << r.executedSteps << " steps, " << r.invocations << " invocations, "
            << r.recoveries << " recoveries (goal " << counts[0] << ", frontier " << counts[1]
            << ", kept " << counts[2] << ", none " << counts[3] << ")"
            << (r.failure.empty() ? "" : ": ") << r.failure << "; max |T| " << r.maxTreeSize
            << ", max init+update " << r.maxInitializeSeconds << " s, mean replan "
            << r.meanPlanningSeconds << " s\n";
  if (!r.reached) std::cout << r.trace;
  return r;
}

}  // namespace

// Sec. 4.5 / Fig. 15: Corridor is a dead end behind the robot's back; the robot must explore out
// of it, cross the staircase and enter the goal room.
TEST(SensorBasedPlannerSlow, CorridorWalkReachesTheGoal) {
  const int seeds =
      std::getenv("WOS_CORRIDOR_SEEDS") ? std::atoi(std::getenv("WOS_CORRIDOR_SEEDS")) : 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    const ptest::WalkResult r =
        walkScenario("corridor", static_cast<std::uint64_t>(seed), 2.0, 3000, 300);
    EXPECT_EQ(r.failure, "") << "seed " << seed;
    EXPECT_TRUE(r.reached) << "seed " << seed;
  }
}

// The small stairs map over several seeds: every walk reaches the goal with checked steps.
TEST(SensorBasedPlannerSlow, StairsWalksOverSeeds) {
  const Scenario s = ptest::stairsScenario();
  const ElevationMap truth = buildElevationMap(s);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SensorBasedFootstepPlanner sp({}, {}, seed);
    const ptest::WalkResult r =
        ptest::simulateWalk(sp, truth, initialStance(s, truth), s.goal, s.foot, 1.5, 1500, 80);
    EXPECT_EQ(r.failure, "") << "seed " << seed;
    EXPECT_TRUE(r.reached) << "seed " << seed;
  }
}

// The other scenarios of the paper (Ditch has holes: the robot must never step on one). Safety
// is asserted on every run (every executed step passes the independent checker on the ground
// truth, validate() holds, the tree is reused); reaching G as a lower bound on the successes
// over seeds 1-2, from a measured run: 2/2 on Rod, Ditch and Spacious, 1/2 on Maze (seed 2 walks
// into a pocket between the divider wall and a stair crate where the only feasible steps are
// shuffles, and 200,000 recovery iterations find no way out: docs/planner.md).
struct ScenarioCase {
  const char* name;
  int minSuccesses;  // out of seeds 1-2
};

/// Test names and failure messages show the scenario.
void PrintTo(const ScenarioCase& c, std::ostream* os) {
  *os << c.name;
}

class SensorBasedPlannerScenario : public ::testing::TestWithParam<ScenarioCase> {};

TEST_P(SensorBasedPlannerScenario, WalkReachesTheGoal) {
  const ScenarioCase c = GetParam();
  int successes = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const ptest::WalkResult r = walkScenario(c.name, seed, 2.0, 3000, 300);
    successes += r.reached;
    if (!r.reached) {  // the only acceptable way to fail: stuck, never an unsafe step
      EXPECT_NE(r.failure.find("no step to take"), std::string::npos)
          << c.name << " seed " << seed << ": " << r.failure;
    }
  }
  EXPECT_GE(successes, c.minSuccesses) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Paper, SensorBasedPlannerScenario,
                         ::testing::Values(ScenarioCase{"rod", 2}, ScenarioCase{"ditch", 2},
                                           ScenarioCase{"maze", 1}, ScenarioCase{"spacious", 2}),
                         [](const auto& param) { return std::string(param.param.name); });
