#pragma once
/// @file astar_planner.hpp
/// The weighted A* baseline of Sec. 5 (after the paper's ref. [6]): a best-first search over
/// stances expanded deterministically with the same primitive catalogue U and the same R1-R3
/// checks as the RRT* planner. f = g + w h, with h = (distance from the support foot to the goal
/// region) / (longest primitive) times the smallest possible cost of one step. States are
/// stances, merged when both feet fall in the same (position, yaw) bins.

#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "wos/planning/footstep_planner.hpp"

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
  /// The heuristic h (before the weight w) of a support footstep.
  double heuristic(const Footstep& support) const;

 private:
  struct Node {
    Footstep support;   // f_sup of the stance; f_swg is the parent's support
    double g = 0.0;     // cost from the start
    float apex = 0.0f;  // apex of the incoming step
    std::int32_t parent = -1;
    bool closed = false;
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
};

}  // namespace wos::planning
