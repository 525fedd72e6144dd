#pragma once
// Helpers shared by the sim tests: a small flat scenario and the robot's MJCF.

#include <string>

#include "wos/sim/mujoco_handles.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::sim::testing {

// A flat 4 x 4 m floor at height z0 with one 0.08 m step ahead; feet 0.2 m apart at x = 0.
inline Scenario flatScenario(double z0 = 0.0) {
  Scenario s;
  s.name = "flat";
  s.bounds = {Vec2(-2, -2), Vec2(2, 2)};
  Patch floor;
  floor.center = Vec2(0, 0);
  floor.size = Vec2(4, 4);
  floor.height = z0;
  s.patches.push_back(floor);
  Patch step;
  step.center = Vec2(1.0, 0);
  step.size = Vec2(0.4, 4);
  step.height = z0 + 0.08;
  s.patches.push_back(step);
  s.startLeft = {Vec2(0, 0.1), 0.0};
  s.startRight = {Vec2(0, -0.1), 0.0};
  s.startSwing = Foot::Right;
  s.goal = {Vec2(1.5, 0), 0.5};
  return s;
}

inline std::string robotXml() { return readTextFile(defaultRobotPath()); }

}  // namespace wos::sim::testing
