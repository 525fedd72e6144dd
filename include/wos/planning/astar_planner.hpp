#pragma once
/// @file astar_planner.hpp
/// The weighted A* baseline of Sec. 5 (after the paper's ref. [6]): a best-first search over
/// stances expanded deterministically with the same primitive catalogue U and the same R1-R3
/// checks as the RRT* planner. f = g + w h, with h = (distance from the support foot to the goal
/// region) / (longest primitive) times the smallest possible cost of one step, or
/// (`astar_heuristic=1`) StepLowerBound's steps times that cost. States are stances, merged when
/// both feet fall in the same (position, yaw) bins; with bins of 0 only when they coincide to
/// 1e-6 m and 1e-6 rad, so w = 1 with an admissible, consistent h returns the optimum over the
/// catalogue U, and the least f on the open list is a proven lower bound on it when the search
/// stops early (docs/planner.md, "The A*'s optimum").

#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/step_lower_bound.hpp"

namespace wos::planning {

/// Weighted A* over stances.
class AStarFootstepPlanner : public PlannerBase {
 public:
  /// A planner with the given parameters (astar_weight is w).
  explicit AStarFootstepPlanner(PlannerParameters params = {});

  PlannerStatus setup(const PlanningProblem& problem,
                      std::shared_ptr<const FeasibilityChecker> checker = nullptr) override;
  /// Expands until the goal is popped, the open list empties, the node cap, or `ptc`.
  PlannerStatus solve(const PlannerTerminationCondition& ptc) override;
  std::optional<FootstepPlan> bestPlan() const override;
  PlannerStatistics statistics() const override;
  std::string name() const override { return "astar"; }
  /// The heuristic h (before the weight w) of the stance (swing, support); `swingByStep`: the
  /// swing foot is the support of the stance before (false for the initial stance).
  double heuristic(const Footstep& swing, const Footstep& support, bool swingByStep) const;
  /// A proven lower bound on the cost of every plan over U from the start: h of the initial
  /// stance, or, if the states are exact (both bins 0) and w = 1, the least f on the open list
  /// (the optimum once it is found; +inf once the open list is exhausted without a plan).
  double costLowerBound() const;
  /// A proven lower bound on the cost of every plan from the start by any planner (the RRT*'s
  /// included, whose steps need not be primitives): the step lower bound of the initial stance
  /// with R2's reach (StepReach::ofKinematics) times the cheapest step cost. Builds that bound
  /// (O(cells x cells within its D2)) on each call; 0 before setup().
  double kinematicLowerBound() const;
  /// True if both bins are 0 (states merged only at 1e-6 m and 1e-6 rad).
  bool exactStates() const { return params_.astar.positionBin == 0 && params_.astar.yawBin == 0; }
  /// The step lower bound the heuristic uses (valid() only with `astar_heuristic=1`).
  const StepLowerBound& stepLowerBound() const { return bound_; }
  /// Stances whose h is +inf (no plan from them): never put on the open list.
  std::uint64_t deadEnds() const { return deadEnds_; }

 private:
  struct Node {
    Footstep support;   // f_sup of the stance; f_swg is the parent's support
    double g = 0.0;     // cost from the start
    float apex = 0.0f;  // apex of the incoming step
    std::int32_t parent = -1;
    bool closed = false;
    bool dead = false;  // h = +inf: no plan from here, never expanded
  };
  struct Key {
    std::int32_t q[6];
    friend bool operator==(const Key& a, const Key& b) {
      for (int i = 0; i < 6; ++i)
        if (a.q[i] != b.q[i]) return false;
      return true;
    }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  struct OpenEntry {
    double f, h;
    std::uint64_t order;
    std::int32_t node;
  };
  Key keyOf(const Footstep& swing, const Footstep& support) const;
  const Footstep& swingOf(std::int32_t n) const {
    return nodes_[static_cast<std::size_t>(n)].parent < 0
               ? rootSwing_
               : nodes_[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(n)].parent)]
                     .support;
  }
  void push(std::int32_t n);

  PlannerParameters params_;
  Footstep rootSwing_;
  std::vector<Node> nodes_;
  std::unordered_map<Key, std::int32_t, KeyHash> index_;
  std::vector<OpenEntry> open_;  // binary heap
  std::uint64_t pushes_ = 0;
  std::int32_t goal_ = -1;
  double stepCostLowerBound_ = 1.0;
  StepLowerBound bound_;
  double rootBound_ = 0.0;  // h of the initial stance
  std::uint64_t deadEnds_ = 0;
  bool exhausted_ = false;
};

}  // namespace wos::planning
