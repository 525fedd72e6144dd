#pragma once
/// @file termination.hpp
/// When a planner stops (OMPL's PlannerTerminationCondition): a predicate over the planner's
/// progress, composable with || and &&. The off-line planner uses a time budget Delta T (Sec.
/// 3.2); benchmarks use iteration budgets; the on-line planner (Sec. 4.3) adds cancellation and
/// the remaining step time.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>

namespace wos::planning {

/// What a termination condition may look at.
struct PlannerProgress {
  std::uint64_t iterations = 0;  ///< iterations done so far in this solve()
  double elapsedSeconds = 0.0;   ///< wall time since solve() started [s]
  /// Computes c(v*) so far on demand (costly conditions only pay when they ask).
  std::function<double()> bestCostFn;
  /// c(v*) so far [cost units] (inf: no plan yet).
  double bestCost() const {
    return bestCostFn ? bestCostFn() : std::numeric_limits<double>::infinity();
  }
};

/// A composable stop predicate.
class PlannerTerminationCondition {
 public:
  /// The predicate type.
  using Predicate = std::function<bool(const PlannerProgress&)>;
  /// Never stops by itself.
  PlannerTerminationCondition() : pred_([](const PlannerProgress&) { return false; }) {}
  /// Wraps a predicate.
  explicit PlannerTerminationCondition(Predicate p) : pred_(std::move(p)) {}
  /// True if the planner must stop.
  bool operator()(const PlannerProgress& p) const { return pred_(p); }

  /// Stops when either stops.
  friend PlannerTerminationCondition operator||(PlannerTerminationCondition a,
                                                PlannerTerminationCondition b) {
    return PlannerTerminationCondition(
        [a = std::move(a), b = std::move(b)](const PlannerProgress& p) { return a(p) || b(p); });
  }
  /// Stops when both stop.
  friend PlannerTerminationCondition operator&&(PlannerTerminationCondition a,
                                                PlannerTerminationCondition b) {
    return PlannerTerminationCondition(
        [a = std::move(a), b = std::move(b)](const PlannerProgress& p) { return a(p) && b(p); });
  }

 private:
  Predicate pred_;
};

/// Stops once `seconds` of wall time have passed since solve() started (Delta T).
inline PlannerTerminationCondition timeBudget(double seconds) {
  return PlannerTerminationCondition(
      [seconds](const PlannerProgress& p) { return p.elapsedSeconds >= seconds; });
}
/// Stops after `n` iterations.
inline PlannerTerminationCondition iterationBudget(std::uint64_t n) {
  return PlannerTerminationCondition([n](const PlannerProgress& p) { return p.iterations >= n; });
}
/// Stops once a plan of cost <= `cost` is known.
inline PlannerTerminationCondition costReached(double cost) {
  return PlannerTerminationCondition(
      [cost](const PlannerProgress& p) { return p.bestCost() <= cost; });
}
/// Stops once `flag` is set (from any thread).
inline PlannerTerminationCondition cancelled(const std::atomic<bool>& flag) {
  return PlannerTerminationCondition(
      [&flag](const PlannerProgress&) { return flag.load(std::memory_order_relaxed); });
}
/// Stops as soon as a solution exists.
inline PlannerTerminationCondition solutionFound() {
  return costReached(std::numeric_limits<double>::max());
}

}  // namespace wos::planning
