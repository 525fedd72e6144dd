// Benchmarks of the sensor-based planner (Sec. 4.3) on the fully known Corridor map:
//   bench_plan_sensor --benchmark_filter=UpdateTree
// UpdateTree (Procedure 6) against the tree size, with kappa-bar = 5 (the paper) and without a
// depth limit; and a whole replan() with no expansion (checker precomputation, InitializeTree,
// UpdateTree), the part of Delta T^j not left to ExpandTree.
#include <benchmark/benchmark.h>

#include <memory>

#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/sensor_based_planner.hpp"
#include "wos/terrain/scenario.hpp"

namespace {

using namespace wos;
using namespace wos::planning;

PlanningProblem corridor() {
  return PlanningProblem::fromScenario(
      loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/corridor.yaml"));
}

// range(0): ExpandTree iterations building the tree; range(1): kappa-bar.
void UpdateTree(benchmark::State& state) {
  const PlanningProblem p = corridor();
  FootstepPlanner planner({}, 1);
  planner.setSensedHeightRule(SensedHeightRule{});
  planner.setup(p);
  planner.solve(iterationBudget(static_cast<std::uint64_t>(state.range(0))));
  std::size_t visited = 0;
  for (auto _ : state) visited = planner.updateTree(static_cast<int>(state.range(1))).visited;
  state.counters["tree"] = static_cast<double>(planner.tree().size());
  state.counters["visited"] = static_cast<double>(visited);
}
BENCHMARK(UpdateTree)->ArgsProduct({{2000, 8000, 32000}, {5, 1000}})->Unit(benchmark::kMillisecond);

// replan() with a zero iteration budget, following the previous plan's first step each time.
void ReplanWithoutExpansion(benchmark::State& state) {
  const PlanningProblem p = corridor();
  SensorBasedFootstepPlanner sp({}, {}, 1);
  sp.replan(p.start, p.goal, p.map, p.foot,
            iterationBudget(static_cast<std::uint64_t>(state.range(0))));
  const Stance s = p.start;
  double init = 0, pre = 0, update = 0;
  for (auto _ : state) {
    // Re-plan from the same stance: the whole tree is reused and re-checked to kappa-bar.
    sp.replan(s, p.goal, p.map, p.foot, iterationBudget(0));
    init += sp.statistics().initializeSeconds;
    pre += sp.statistics().precomputeSeconds;
    update += sp.statistics().updateSeconds;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["tree"] = static_cast<double>(sp.tree().size());
  state.counters["init_ms"] = 1e3 * init / n;
  state.counters["precompute_ms"] = 1e3 * pre / n;
  state.counters["update_ms"] = 1e3 * update / n;
}
BENCHMARK(ReplanWithoutExpansion)->Arg(2000)->Arg(8000)->Arg(32000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
