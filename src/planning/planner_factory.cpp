#include "wos/planning/planner_factory.hpp"

#include <cstdlib>
#include <filesystem>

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

namespace {

// `nameOrPath` itself if it is a file, else $WOS_DATA_DIR/SUBDIR/NAME.yaml or
// data/SUBDIR/NAME.yaml.
std::string resolveData(const std::string& nameOrPath, const std::string& subdir,
                        const std::string& field, const std::string& what) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(nameOrPath)) return nameOrPath;
  std::vector<std::string> tried;
  if (const char* d = std::getenv("WOS_DATA_DIR"))
    tried.push_back(std::string(d) + "/" + subdir + "/" + nameOrPath + ".yaml");
  tried.push_back("data/" + subdir + "/" + nameOrPath + ".yaml");
  for (const std::string& t : tried)
    if (fs::is_regular_file(t)) return t;
  throw InputError(nameOrPath, field,
                   "no such file or " + what + " name (looked in " + tried.back() + ")");
}

}  // namespace

std::string resolveScenario(const std::string& nameOrPath) {
  return resolveData(nameOrPath, "scenarios", "scenario", "scenario");
}

std::string resolvePlannerParameters(const std::string& nameOrPath) {
  return resolveData(nameOrPath, "planner", "--params", "parameter set");
}

}  // namespace wos::planning
