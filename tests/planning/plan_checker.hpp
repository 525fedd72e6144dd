#pragma once
// An independent checker of footstep plans against R1-R3 (Sec. 3.2.1). It shares no code with
// the planner's checks: cells under a rectangle or a disc are found by brute force with the
// separating axis theorem, the swing is sampled densely through SwingTrajectory::atPhase, and the
// R2 inequalities are written out again.

#include <string>
#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/planning/planner_parameters.hpp"
#include "wos/terrain/elevation_map.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::planning::ptest {

/// Every violation found in `plan` ("" entries are never added); empty if the plan is feasible.
std::vector<std::string> checkPlan(const ElevationMap& map, const PlannerParameters& params,
                                   const FootGeometry& foot, const FootstepPlan& plan);
/// The plan's cost under `weights` recomputed from its footsteps (Eqs. 5-7).
double planCost(const ElevationMap& map, const PlannerParameters& params, const FootstepPlan& plan);
/// The same for a sole other than the default one (l_4 depends on the footprint).
double planCost(const ElevationMap& map, const PlannerParameters& params, const FootGeometry& foot,
                const FootstepPlan& plan);

/// Cells whose square overlaps the rectangle with positive area, by brute force.
std::vector<CellIndex> cellsUnderRect(const ElevationMap& map, const OrientedRect& r);
/// Cells whose square overlaps the disc with positive area, by brute force.
std::vector<CellIndex> cellsUnderDisc(const ElevationMap& map, const Vec2& c, double radius);

}  // namespace wos::planning::ptest
