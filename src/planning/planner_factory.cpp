#include "wos/planning/planner_factory.hpp"

#include <cstdlib>
#include <filesystem>

#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/astar_planner.hpp"

namespace wos::planning {

PlannerParameters makeParameters(Criterion criterion, const std::string& paramsFile,
                                 const std::vector<std::string>& overrides) {
  PlannerParameters p;
  if (!paramsFile.empty()) p = loadPlannerParameters(resolvePlannerParameters(paramsFile));
  p.setCriterion(criterion);
  for (const std::string& kv : overrides) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set", kv, "expected KEY=VALUE", kv);
    p.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  p.validate("--set");
  return p;
}

std::unique_ptr<PlannerBase> makePlanner(const std::string& name, const PlannerParameters& p,
                                         std::uint64_t seed) {
  if (name == "rrt") return std::make_unique<FootstepPlanner>(p, seed);
  if (name == "astar") return std::make_unique<AStarFootstepPlanner>(p);
  throw InputError("", "planner", "must be rrt or astar", name);
}

std::string resolveScenario(const std::string& nameOrPath) {
  return resolveDataFile(nameOrPath, "scenarios", "scenario", "scenario");
}

std::string resolvePlannerParameters(const std::string& nameOrPath) {
  return resolveDataFile(nameOrPath, "planner", "--params", "parameter set");
}

}  // namespace wos::planning
