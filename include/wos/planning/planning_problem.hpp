#pragma once
/// @file planning_problem.hpp
/// The input of the footstep planner (Sec. 3.2): the initial stance (f_swg^ini, f_sup^ini), the
/// goal region G and the elevation map M_z. The time budget is not part of the problem: it is a
/// termination condition (termination.hpp), as in OMPL.

#include <memory>
#include <optional>

#include "wos/core/types.hpp"
#include "wos/terrain/elevation_map.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::planning {

/// What the planner is asked to solve.
struct PlanningProblem {
  std::shared_ptr<const ElevationMap> map;  ///< M_z (off-line: fully known)
  Stance start;                             ///< (f_swg^ini, f_sup^ini); heights as on the map
  GoalRegion goal;                          ///< G
  FootGeometry foot;                        ///< the sole (footprint of every footstep)
  /// Where p_rand is drawn (Sec. 3.2.3, "randomly selected on the xy-plane"); none: the map.
  std::optional<Bounds> samplingBounds;

  /// The problem of a scenario: its map, initial stance, goal and sole.
  static PlanningProblem fromScenario(const Scenario& s);
  /// The problem of a scenario on another map of its world (e.g. one built on-line): the initial
  /// stance's heights are read from `map`.
  static PlanningProblem fromScenario(const Scenario& s, std::shared_ptr<const ElevationMap> map);
  /// The sampling region: samplingBounds or the map's bounds.
  Bounds sampling() const { return samplingBounds ? *samplingBounds : map->bounds(); }
};

}  // namespace wos::planning
