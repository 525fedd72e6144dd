// Mapping benchmarks: one depth frame (depth -> cloud -> Kalman fusion -> global map), the issue's
// target being under 5 ms per frame at 160x120 or more.
#include <benchmark/benchmark.h>

#include "wos/perception/elevation_mapper.hpp"
#include "wos/perception/heightfield_raycast.hpp"

using namespace wos;
using namespace wos::perception;

namespace {

ElevationMap world() {
  ElevationMap m(Bounds{Vec2(-2, -4), Vec2(8, 4)}, 0.02, 0.0f);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const Vec2 c = m.center({ix, iy});
      if (c.x() > 1.0 && c.x() < 2.5)
        m.set({ix, iy}, 0.08f * (1 + static_cast<int>((c.x() - 1.0) / 0.3)));
    }
  return m;
}

void BM_MapOneFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const ElevationMap truth = world();
  const auto K = CameraIntrinsics::fromVerticalFov(w, h, 0.785);
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.7);
  const StructuredLightNoise noise;
  std::mt19937_64 rng(1);
  DepthImage img;
  renderDepth(truth, K, pose, img, &noise, &rng);
  ElevationMapper mapper(truth.bounds(), 0.02);
  mapper.recenter(Vec2(1.5, 0.0));
  PointCloud cloud;
  for (auto _ : state) {
    depthToPointCloud(img, K, pose, noise, cloud);
    mapper.integrate(cloud);
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
}
BENCHMARK(BM_MapOneFrame)->Args({160, 120})->Args({320, 240})->Unit(benchmark::kMillisecond);

void BM_Snapshot(benchmark::State& state) {
  ElevationMapper mapper(Bounds{Vec2(-2, -4), Vec2(8, 4)}, 0.02);
  for (auto _ : state) benchmark::DoNotOptimize(mapper.snapshot());
}
BENCHMARK(BM_Snapshot)->Unit(benchmark::kMillisecond);

void BM_RenderSyntheticDepth(benchmark::State& state) {
  const ElevationMap truth = world();
  const auto K = CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.7);
  DepthImage img;
  for (auto _ : state) renderDepth(truth, K, pose, img);
}
BENCHMARK(BM_RenderSyntheticDepth)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
