#pragma once
// Small maps built in code and the scenario files, for the planning tests.

#include <cstdlib>
#include <string>

#include "wos/planning/planner_parameters.hpp"
#include "wos/planning/planning_problem.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::planning::ptest {

/// A flat floor of `sx` x `sy` m at z = 0 with the start stance at (0.5, sy/2) facing +x and a
/// goal of radius 0.5 m at (goalX, sy/2).
inline Scenario flatScenario(double sx, double sy, double goalX) {
  Scenario s;
  s.name = "flat";
  s.bounds = {Vec2(0, 0), Vec2(sx, sy)};
  s.patches.push_back({Vec2(sx / 2, sy / 2), Vec2(sx, sy), 0.0, 0.0, "floor"});
  s.startLeft = {Vec2(0.5, sy / 2 + 0.1), 0.0};
  s.startRight = {Vec2(0.5, sy / 2 - 0.1), 0.0};
  s.startSwing = Foot::Right;
  s.goal = {Vec2(goalX, sy / 2), 0.5};
  return s;
}

/// A 4 x 3 m floor with a 0.08 m step up at x = 1.6 (0.4 m deep), a 0.16 m tread behind it, a
/// step down and a wall with a gap: a small world of stairs exercising R1-R3.
inline Scenario stairsScenario() {
  Scenario s = flatScenario(4.0, 3.0, 3.4);
  s.name = "stairs";
  s.patches.push_back({Vec2(1.8, 1.5), Vec2(0.4, 3.0), 0.0, 0.08, "step 1"});
  s.patches.push_back({Vec2(2.2, 1.5), Vec2(0.4, 3.0), 0.0, 0.16, "step 2"});
  s.patches.push_back({Vec2(2.6, 1.5), Vec2(0.4, 3.0), 0.0, 0.08, "step 3"});
  s.patches.push_back({Vec2(1.0, 0.6), Vec2(0.04, 1.2), 0.0, 0.05, "rod"});
  s.patches.push_back({Vec2(1.0, 2.55), Vec2(0.3, 0.9), 0.0, 1.2, "wall"});
  return s;
}

/// `p` with the A* searching exact states (no position or yaw bins) with heuristic weight
/// `weight` and the admissible step bound as its heuristic (astar_heuristic = 1).
inline PlannerParameters exactStateAStar(PlannerParameters p, double weight = 1.0) {
  p.astar.weight = weight;
  p.astar.positionBin = 0.0;
  p.astar.yawBin = 0.0;
  p.astar.heuristic = 1.0;
  return p;
}

/// The path of a scenario file of data/scenarios.
inline std::string scenarioPath(const std::string& name) {
  const char* dir = std::getenv("WOS_DATA_DIR");
  return std::string(dir ? dir : WOS_SOURCE_DIR "/data") + "/scenarios/" + name + ".yaml";
}

}  // namespace wos::planning::ptest
