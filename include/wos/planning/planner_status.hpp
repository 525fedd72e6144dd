#pragma once
/// @file planner_status.hpp
/// The one status of footstep planning, off-line (Algorithm 1, the weighted A*) and on-line
/// (Algorithm 2): what setup(), solve() and replan() report.

#include <string>

namespace wos::planning {

/// Outcome of a planner's setup(), solve() or (on-line) replan().
enum class PlannerStatus {
  /// setup(): the problem is valid and the planner ready to solve(), no plan reaching G yet
  Ready,
  /// A complete plan reaching G exists (on-line: V_goal not empty, Eq. 8)
  ExactSolution,
  /// On-line, V_goal empty: a partial plan to argmin_{V_fron} c + g (Eq. 24)
  Frontier,
  /// On-line, V_goal and V_fron empty: the still-valid part of the previous plan (Fig. 17), up
  /// to its deepest vertex that still has a child (a feasible next step)
  KeptValidPart,
  /// On-line: nothing, not even the previous plan survives UpdateTree
  NoPlan,
  /// Stopped by the termination condition with no plan reaching G
  Timeout,
  /// G is unreachable: A* expanded every reachable state, or RRT*'s ReachableRegion proved it
  Exhausted,
  /// (A*) the node cap was reached with no plan
  MemoryLimit,
  /// The start stance violates R1 (on-line: on M_z^j) or R2, or its feet are the same foot
  InvalidStart,
  /// The goal region lies off the map or has no positive radius
  InvalidGoal,
  /// solve() before a successful setup()
  NotSetUp,
};

/// "ready", "exact_solution", "frontier", "kept_valid_part", "no_plan", "timeout", "exhausted",
/// "memory_limit", "invalid_start", "invalid_goal", "not_set_up".
std::string toString(PlannerStatus s);

/// True for the statuses that come with a plan to walk: ExactSolution, Frontier, KeptValidPart.
constexpr bool hasPlan(PlannerStatus s) {
  return s == PlannerStatus::ExactSolution || s == PlannerStatus::Frontier ||
         s == PlannerStatus::KeptValidPart;
}

/// True for what a successful setup() returns: Ready, or ExactSolution when the start stance is
/// already in G.
constexpr bool readyToSolve(PlannerStatus s) {
  return s == PlannerStatus::Ready || s == PlannerStatus::ExactSolution;
}

}  // namespace wos::planning
