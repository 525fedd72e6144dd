#pragma once
/// @file planner_factory.hpp
/// What `wos plan` and `wos bench plan` share: building the parameters from a criterion, a YAML
/// file and KEY=VALUE overrides; building a planner by name; finding a scenario by name.

#include <memory>
#include <string>
#include <vector>

#include "wos/planning/footstep_planner.hpp"

namespace wos::planning {

/// Parameters: defaults, then `paramsFile` (if not empty; a path or a name of data/planner, see
/// resolvePlannerParameters), then the criterion's weights, then
/// each "key=value" of `overrides` (in order). Validated; throws InputError.
PlannerParameters makeParameters(Criterion criterion, const std::string& paramsFile,
                                 const std::vector<std::string>& overrides);
/// "rrt" (FootstepPlanner, seeded) or "astar" (AStarFootstepPlanner); throws InputError.
std::unique_ptr<PlannerBase> makePlanner(const std::string& name, const PlannerParameters& p,
                                         std::uint64_t seed);
/// A scenario path: `nameOrPath` itself if it is a file, else
/// $WOS_DATA_DIR/scenarios/NAME.yaml or data/scenarios/NAME.yaml; throws InputError.
std::string resolveScenario(const std::string& nameOrPath);
/// A planner parameter file: `nameOrPath` itself if it is a file, else
/// $WOS_DATA_DIR/planner/NAME.yaml or data/planner/NAME.yaml ("paper", "recommended"); throws
/// InputError.
std::string resolvePlannerParameters(const std::string& nameOrPath);

}  // namespace wos::planning
