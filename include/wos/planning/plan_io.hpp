#pragma once
/// @file plan_io.hpp
/// plan.json: the result of one planner run (docs/planner.md lists every field). `footsteps` are
/// f^1..f^n with t = t_s^j, the start of step j [s]; `steps` are phi^1..phi^(n-2), phi^j taking
/// the foot from f^j to f^(j+2), with sampled points [t, x, y, z, theta].

#include <nlohmann/json.hpp>

#include <string>

#include "wos/core/footstep_plan.hpp"
#include "wos/planning/footstep_planner.hpp"

namespace wos::planning {

/// What a run was asked to do (echoed into plan.json).
struct PlanRunInfo {
  std::string scenario;                    ///< scenario file or name
  Criterion criterion = Criterion::Steps;  ///< the optimality criterion
  std::uint64_t seed = 1;                  ///< RNG seed
  double budgetSeconds = 0.0;              ///< time budget Delta T [s] (0: none)
  std::uint64_t iterationBudget = 0;       ///< iteration budget (0: none)
  PlannerParameters parameters;            ///< the parameters used
  FootGeometry foot;                       ///< the sole
  int samplesPerStep = 21;                 ///< points sampled along each swing trajectory
};

/// The plan as JSON: footsteps f^1..f^n {foot, x, y, z, theta, t}.
nlohmann::json footstepsToJson(const FootstepPlan& plan);
/// The steps as JSON: {from, to, apex_height, duration, single_support, double_support, points}.
nlohmann::json stepsToJson(const FootstepPlan& plan, int samplesPerStep);
/// The whole plan.json of a run; `withTree` adds the RRT* tree (vertices and parent links).
nlohmann::json planToJson(const PlannerBase& planner, PlannerStatus status, const PlanRunInfo& info,
                          bool withTree);
/// The tree as JSON: {"support": [[x, y, z, theta, foot], ...], "parent": [...]} over the
/// vertices alive (compact numbering).
nlohmann::json treeToJson(const FootstepTree& tree);
/// Reads the footsteps and steps of a plan.json back into a FootstepPlan (for gait generation).
/// Throws InputError naming `source` on a malformed document.
FootstepPlan planFromJson(const nlohmann::json& j, const std::string& source = "plan.json");
/// Reads the plan.json file `path` (planFromJson); `document`, if given, receives the whole
/// JSON document. Throws InputError naming `path` if it cannot be read (a folder, a missing
/// file), is not JSON, or is not a plan.
FootstepPlan loadPlanFile(const std::string& path, nlohmann::json* document = nullptr);

}  // namespace wos::planning
