// Terrain benchmarks: footprint iteration (the inner loop of requirement R1) and the clearance map.
#include <benchmark/benchmark.h>

#include <random>

#include "wos/terrain/clearance_map.hpp"
#include "wos/terrain/scenario.hpp"

using namespace wos;

namespace {

ElevationMap stairs(double side) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(side, side)}, 0.02, 0.0f);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const Vec2 c = m.center({ix, iy});
      m.set({ix, iy}, 0.08f * static_cast<float>(static_cast<int>(c.x() / 0.4) % 5));
      if (static_cast<int>(c.y() / 0.5) % 4 == 3 && static_cast<int>(c.x() / 0.5) % 3 == 0)
        m.set({ix, iy}, 1.2f);  // crates
    }
  return m;
}

// One R1-style query: is every cell under a 0.25 x 0.13 m sole at the same height?
void BM_FootprintHeight(benchmark::State& state) {
  const ElevationMap m = stairs(10.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(0.5, 9.5), yaw(-3.14, 3.14);
  std::vector<OrientedRect> rects;
  for (int i = 0; i < 1024; ++i) rects.push_back({Vec2(pos(rng), pos(rng)), yaw(rng), 0.25, 0.13});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(footprintHeight(m, rects[i++ & 1023]));
  }
}
BENCHMARK(BM_FootprintHeight);

// Visiting every cell under a rotated sole (no early exit).
void BM_FootprintCells(benchmark::State& state) {
  const ElevationMap m = stairs(4.0);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pos(0.5, 3.5), yaw(-3.14, 3.14);
  std::vector<OrientedRect> rects;
  for (int i = 0; i < 1024; ++i) rects.push_back({Vec2(pos(rng), pos(rng)), yaw(rng), 0.25, 0.13});
  std::size_t i = 0, cells = 0;
  for (auto _ : state) {
    float acc = 0;
    m.forEachCellIn(rects[i++ & 1023], [&](const CellIndex& c) {
      acc += m.at(c);
      ++cells;
      return true;
    });
    benchmark::DoNotOptimize(acc);
  }
  state.counters["cells/query"] =
      benchmark::Counter(static_cast<double>(cells) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_FootprintCells);

// The clearance map of a side x side map with 6 levels.
void BM_Clearance(benchmark::State& state) {
  const ElevationMap m = stairs(static_cast<double>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(computeClearance(m, 0.16));
  state.counters["cells"] = static_cast<double>(m.cellsX()) * m.cellsY();
}
BENCHMARK(BM_Clearance)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
