// Benchmarks of the IS-MPC QP (C = 100: 300 variables, 3 dense equality rows, 600 two-sided
// rows) on the real sequence of QPs of a walk, solved in order and warm-started from the shifted
// previous active set as in the controller. Besides Google Benchmark's repetitions (median), the
// program first times every solve of the sequence on its own and prints the median, p90, p99 and
// maximum per QP.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "plan_builder.hpp"
#include "wos/gait/gait_generator.hpp"

using namespace wos;
using namespace wos::gait;

namespace {

// One recorded control step: the QP and the warm-start guess the controller used for it.
struct Instance {
  qp::BandedQp qp;
  std::vector<qp::RowState> guess;
};

// A walk up and down a turning staircase, the QPs recorded at every control step.
std::vector<Instance> recordWalk(const GaitParams& params, const FootstepPlan& plan) {
  std::vector<Instance> seq;
  GaitGenerator gen(plan, params);
  std::vector<qp::RowState> prev(
      static_cast<std::size_t>(GaitGenerator::kRowsPerStage * params.horizon),
      qp::RowState::Inactive);
  while (!gen.finished()) {
    gen.step();
    seq.push_back({gen.lastQp(), prev});
    const auto& act = gen.lastSolution().active;
    const std::size_t shift = GaitGenerator::kRowsPerStage;
    for (std::size_t r = 0; r < prev.size(); ++r)
      prev[r] = r + shift < act.size() ? act[r + shift] : qp::RowState::Inactive;
  }
  return seq;
}

FootstepPlan benchPlan() {
  std::vector<test::StepSpec> s{{0.1, 0.0, 0.0}};
  for (int i = 0; i < 6; ++i) s.push_back({0.2, 0.15, 0.12});
  for (int i = 0; i < 6; ++i) s.push_back({0.2, -0.15, -0.12});
  for (int i = 0; i < 6; ++i) s.push_back({0.2, 0.0, 0.0});
  s.push_back({0.0, 0.0, 0.0});
  return test::makePlan(s);
}

const std::vector<Instance>& paperSequence() {
  static const std::vector<Instance> seq = recordWalk(GaitParams{}, benchPlan());
  return seq;
}

const std::vector<Instance>& tightSequence() {
  static const std::vector<Instance> seq = recordWalk(test::tightParams(), test::tightPlan());
  return seq;
}

void solveSequence(benchmark::State& state, const std::vector<Instance>& seq, bool warm) {
  const qp::QpDims dims = seq.front().qp.dims();
  qp::DualActiveSetSolver solver(dims);
  qp::QpSolution sol(dims);
  std::size_t i = 0;
  long changes = 0, active = 0;
  for (auto _ : state) {
    const Instance& in = seq[i];
    if (warm) std::copy(in.guess.begin(), in.guess.end(), sol.active.begin());
    const qp::QpStatus st = solver.solve(in.qp, sol, warm);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(sol.x.data());
    changes += sol.iterations;
    active += sol.activeCount;
    i = (i + 1) % seq.size();
  }
  state.counters["qps"] = static_cast<double>(seq.size());
  state.counters["changes/qp"] =
      benchmark::Counter(static_cast<double>(changes), benchmark::Counter::kAvgIterations);
  state.counters["active/qp"] =
      benchmark::Counter(static_cast<double>(active), benchmark::Counter::kAvgIterations);
}

void BM_IsMpcQp_Warm(benchmark::State& s) {
  solveSequence(s, paperSequence(), true);
}
void BM_IsMpcQp_Cold(benchmark::State& s) {
  solveSequence(s, paperSequence(), false);
}
void BM_IsMpcQpTight_Warm(benchmark::State& s) {
  solveSequence(s, tightSequence(), true);
}
void BM_IsMpcQpTight_Cold(benchmark::State& s) {
  solveSequence(s, tightSequence(), false);
}

// The whole control step: sample the box, build the QP, solve, integrate.
void BM_GaitStep(benchmark::State& state) {
  const FootstepPlan plan = benchPlan();
  auto gen = std::make_unique<GaitGenerator>(plan);
  for (auto _ : state) {
    if (gen->finished()) {
      state.PauseTiming();
      gen = std::make_unique<GaitGenerator>(plan);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(gen->step().com.data());
  }
}

BENCHMARK(BM_IsMpcQp_Warm)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_IsMpcQp_Cold)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_IsMpcQpTight_Warm)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_IsMpcQpTight_Cold)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_GaitStep)->Unit(benchmark::kMicrosecond)->Repetitions(10)->ReportAggregatesOnly(true);

// Per-solve timing over the sequence, `passes` times, warm-started: percentiles in microseconds.
void percentiles(const char* name, const std::vector<Instance>& seq, bool warm, int passes) {
  const qp::QpDims dims = seq.front().qp.dims();
  qp::DualActiveSetSolver solver(dims);
  qp::QpSolution sol(dims);
  std::vector<double> us;
  us.reserve(seq.size() * static_cast<std::size_t>(passes));
  int failures = 0;
  for (int p = 0; p < passes; ++p)
    for (const Instance& in : seq) {
      if (warm) std::copy(in.guess.begin(), in.guess.end(), sol.active.begin());
      const auto t0 = std::chrono::steady_clock::now();
      const qp::QpStatus st = solver.solve(in.qp, sol, warm);
      const auto t1 = std::chrono::steady_clock::now();
      failures += st != qp::QpStatus::Optimal;
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))];
  };
  std::printf(
      "%-28s %5zu QPs x %d: median %7.2f us  p90 %7.2f us  p99 %7.2f us  max %7.2f us  (%d not "
      "optimal)\n",
      name, seq.size(), passes, at(0.5), at(0.9), at(0.99), us.back(), failures);
}

}  // namespace

int main(int argc, char** argv) {
  std::printf(
      "IS-MPC QP, C = 100 (n = 300, 3 equality rows, 600 two-sided rows), per-solve timing:\n");
  percentiles("paper parameters, warm", paperSequence(), true, 20);
  percentiles("paper parameters, cold", paperSequence(), false, 20);
  percentiles("tight variant, warm", tightSequence(), true, 20);
  percentiles("tight variant, cold", tightSequence(), false, 20);
  std::fflush(stdout);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
