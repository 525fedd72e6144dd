// Micro-benchmarks of the footstep planner's hot paths on the paper's scenarios:
//   bench_planning --benchmark_filter=Iteration
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "wos/planning/footstep_planner.hpp"
#include "wos/terrain/scenario.hpp"

namespace {

using namespace wos;
using namespace wos::planning;

const char* kScenarios[] = {"rod", "ditch", "corridor", "maze", "spacious"};

PlanningProblem problem(int i) {
  return PlanningProblem::fromScenario(
      loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/" + kScenarios[i] + ".yaml"));
}

// Full iterations of Procedure 1 on a growing tree (the figure the paper reports per second).
void Iteration(benchmark::State& state) {
  const PlanningProblem p = problem(static_cast<int>(state.range(0)));
  FootstepPlanner planner({}, 1);
  planner.setup(p);
  for (auto _ : state) benchmark::DoNotOptimize(planner.iterate());
  state.counters["tree"] = static_cast<double>(planner.tree().size());
  state.counters["B/vertex"] = planner.tree().memory().bytesPerVertex();
  state.SetLabel(kScenarios[state.range(0)]);
}
BENCHMARK(Iteration)->DenseRange(0, 4)->Iterations(50000)->Unit(benchmark::kMicrosecond);

// R1 on random poses of the map.
void R1(benchmark::State& state) {
  const PlanningProblem p = problem(3);
  const FeasibilityChecker ck(p.map, PlannerParameters{}, p.foot);
  std::mt19937_64 rng(1);
  const Bounds b = p.map->bounds();
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()),
      ua(-3.14, 3.14);
  for (auto _ : state) benchmark::DoNotOptimize(ck.footstepHeight(Vec2(ux(rng), uy(rng)), ua(rng)));
}
BENCHMARK(R1);

// Procedure 2 on steps from a feasible footstep to a primitive's landing.
void SwingEngine(benchmark::State& state) {
  const PlanningProblem p = problem(0);
  const FeasibilityChecker ck(p.map, PlannerParameters{}, p.foot);
  const PrimitiveCatalogue u;
  std::mt19937_64 rng(2);
  std::vector<std::pair<Footstep, Footstep>> pairs;
  const Bounds b = p.map->bounds();
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y());
  while (pairs.size() < 2000) {
    Footstep a{Foot::Left, Vec3(ux(rng), uy(rng), 0), 0};
    const auto za = ck.footstepHeight(a.xy(), 0);
    if (!za) continue;
    a.position.z() = *za;
    Footstep sup = PrimitiveCatalogue::apply(a, u.forSupport(Foot::Left)[rng() % 20]);
    Footstep c = PrimitiveCatalogue::apply(sup, u.forSupport(sup.foot)[rng() % 20]);
    const auto zc = ck.footstepHeight(c.xy(), c.theta);
    if (!zc) continue;
    c.position.z() = *zc;
    pairs.emplace_back(a, c);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, c] = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(ck.swingApex(a, c));
  }
}
BENCHMARK(SwingEngine);

// Exact nearest vertex under mu in a tree of the given size.
void NearestVertex(benchmark::State& state) {
  const PlanningProblem p = problem(4);
  FootstepPlanner planner({}, 1);
  planner.setup(p);
  while (planner.tree().size() < static_cast<std::size_t>(state.range(0))) planner.iterate();
  std::mt19937_64 rng(3);
  const Bounds b = p.map->bounds();
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y());
  for (auto _ : state) benchmark::DoNotOptimize(planner.tree().nearest(Vec2(ux(rng), uy(rng))));
}
BENCHMARK(NearestVertex)->Arg(1000)->Arg(10000)->Arg(30000);

}  // namespace

BENCHMARK_MAIN();
