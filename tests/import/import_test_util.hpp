#pragma once
/// @file import_test_util.hpp
/// Planning on an imported map and checking the plan against the true world.

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plan_checker.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/termination.hpp"

namespace wos::itest {

/// The field of the InputError that `f()` throws, or "<no InputError>" if it throws none.
template <class F>
std::string inputErrorField(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "<no InputError>";
}

/// Plans with the off-line RRT* planner (seed 1) from the scenario's start to its goal on `map`,
/// stopping at the first plan or after `iterations`; nullopt if none was found.
inline std::optional<FootstepPlan> planOn(const Scenario& s, const ElevationMap& map,
                                          std::uint64_t iterations,
                                          const planning::PlannerParameters& params = {}) {
  const auto problem =
      planning::PlanningProblem::fromScenario(s, std::make_shared<const ElevationMap>(map));
  planning::FootstepPlanner planner(params, 1);
  if (planner.setup(problem) != planning::PlannerStatus::Ready) return std::nullopt;
  planner.solve(planning::solutionFound() || planning::iterationBudget(iterations));
  return planner.bestPlan();
}

/// The violations of R1-R3 of `plan` on the true map `truth` (the independent plan checker),
/// joined into one string ("" if none).
inline std::string violationsOn(const ElevationMap& truth, const FootstepPlan& plan,
                                const FootGeometry& foot,
                                const planning::PlannerParameters& params = {}) {
  std::string all;
  for (const std::string& v : planning::ptest::checkPlan(truth, params, foot, plan))
    all += v + "\n";
  return all;
}

}  // namespace wos::itest
