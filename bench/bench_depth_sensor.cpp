// The simulated head depth camera (wos::sim::DepthSensor, one MuJoCo ray per pixel) in the dynamic
// Maze scene: time per capture at 160x120 and 320x240, from the start stance and from inside the
// right channel looking at the staircase.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "wos/perception/depth_camera.hpp"
#include "wos/sim/depth_sensor.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/simulation.hpp"

using namespace wos;

namespace {

// The robot (straight legs) with its base at (x, y) facing yaw [rad], chest and neck pitched
// down [rad]: the head camera looks about 1-3 m ahead.
void placeRobot(sim::Simulation& s, double x, double y, double yaw, double chest, double neck) {
  Eigen::VectorXd q = s.referenceConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(s.nv());
  q(0) = x;
  q(1) = y;
  q(2) = 0.8;
  q(3) = std::cos(0.5 * yaw);
  q(4) = q(5) = 0.0;
  q(6) = std::sin(0.5 * yaw);
  const auto& names = s.layout().jointNames;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (names[j] == "CHEST_P") q(7 + static_cast<int>(j)) = chest;
    if (names[j] == "NECK_P") q(7 + static_cast<int>(j)) = neck;
  }
  s.setState(q, v);
}

// Captures with the tiled, culled ray casting (capture) or one plain mj_ray per pixel
// (captureReference).
void depthCapture(benchmark::State& state, bool reference) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Scenario scenario =
      loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/maze_dynamic.yaml");
  sim::Simulation s(scenario, sim::readTextFile(sim::defaultRobotModelPath()));
  s.updateMovingObstacles(45.0);  // both moving obstacles in the world
  if (state.range(2) == 0) {
    placeRobot(s, 0.0, 9.2, -std::numbers::pi / 2, 0.3,
               0.35);  // start stance, looking at the V wall
  } else {
    placeRobot(s, -1.3, 6.6, -std::numbers::pi / 2, 0.3,
               0.35);  // right channel, looking at the stairs
  }
  const sim::DepthSensor sensor(s, "head_camera", w, h);
  std::vector<float> image(static_cast<std::size_t>(w * h));
  for (auto _ : state) {
    if (reference) {
      sensor.captureReference(s, image.data());
    } else {
      sensor.capture(s, image.data());
    }
    benchmark::DoNotOptimize(image.data());
  }
  int hits = 0;
  for (float d : image) hits += std::isfinite(d) ? 1 : 0;
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(w * h);
  state.counters["geoms"] = s.geomCount();
  state.counters["us_per_ray"] =
      benchmark::Counter(static_cast<double>(w * h), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
void BM_DepthCapture(benchmark::State& state) {
  depthCapture(state, false);
}
void BM_DepthCaptureReference(benchmark::State& state) {
  depthCapture(state, true);
}
BENCHMARK(BM_DepthCapture)
    ->ArgNames({"w", "h", "pose"})
    ->Args({160, 120, 0})
    ->Args({320, 240, 0})
    ->Args({160, 120, 1})
    ->Args({320, 240, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthCaptureReference)
    ->ArgNames({"w", "h", "pose"})
    ->Args({160, 120, 0})
    ->Args({160, 120, 1})
    ->Unit(benchmark::kMillisecond);

// The structured-light noise on a 320x240 image (perception::applyDepthNoise).
void BM_ApplyDepthNoise(benchmark::State& state) {
  perception::DepthImage img;
  img.width = 320;
  img.height = 240;
  img.depth.assign(320 * 240, 2.0f);
  const perception::StructuredLightNoise noise;
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    perception::applyDepthNoise(img, noise, rng);
    benchmark::DoNotOptimize(img.depth.data());
  }
}
BENCHMARK(BM_ApplyDepthNoise)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
