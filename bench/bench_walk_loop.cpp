// The closed loop's speed (issue 13: ">= 5x real time on one core, stabiliser and estimator
// included"): one MPC step (10 ms simulated: 5 control steps of the whole-body IK, the servos and
// MuJoCo's physics, and one IS-MPC QP) of WalkLoop on the stored Spacious seed 4 walk, in four
// configurations. The counter real_time_factor is simulated time over wall time. Run it on one
// core: taskset -c 0 build/bench/bench_walk_loop (or build/bin/, wherever the build puts it).
#include <benchmark/benchmark.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "wos/pipeline/walk_loop.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/terrain/scenario.hpp"

using namespace wos;

namespace {

const std::string kData = std::string(WOS_SOURCE_DIR) + "/data";

FootstepPlan storedPlan() {
  const std::string path = kData + "/plans/walks/spacious_seed4.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  nlohmann::json j;
  in >> j;
  return planning::planFromJson(j, path);
}

// 0: ground truth, no stabiliser, no step adjustment; 1: estimated state (sensors, contact
// detector, floating-base estimator), no stabiliser, no step adjustment; 2: 1 + the stabiliser;
// 3: 2 + step adjustment (the off-line default since 2026-12-22).
pipeline::WalkLoopOptions options(int configuration) {
  pipeline::WalkLoopOptions o;
  o.groundTruthState = configuration == 0;
  o.stabilizer = configuration >= 2;  // explicit: on by default
  o.stepAdjustment = configuration >= 3;
  return o;
}

void WalkLoopMpcStep(benchmark::State& state) {
  const Scenario scenario = loadScenario(kData + "/scenarios/spacious.yaml");
  const std::string robot = sim::readTextFile(kData + "/robots/hrp4like.xml");
  pipeline::WalkLoop loop(scenario, robot, storedPlan(), options(static_cast<int>(state.range(0))));
  const double delta = loop.gaitGenerator().params().delta;
  long steps = 0;
  for (auto _ : state) {
    if (!loop.stepMpc()) {
      state.SkipWithError("the walk ended before the benchmark");
      break;
    }
    ++steps;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * delta, benchmark::Counter::kIsRate);
  state.counters["fell"] = loop.outcome().fell ? 1.0 : 0.0;
}

}  // namespace

// 1500 MPC steps: 15 s of the walk's 41 s (standing start, then single and double supports).
BENCHMARK(WalkLoopMpcStep)
    ->ArgName("configuration")
    ->DenseRange(0, 3)
    ->Iterations(1500)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
