#pragma once
// Helpers shared by the sim tests: a small flat scenario and the robot's MJCF.

#include <string>

#include "wos/sim/mujoco_handles.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos_test_worlds.hpp"

namespace wos::sim::testing {

// A flat 4 x 4 m floor at height z0 with one 0.08 m step ahead (x 0.8-1.2 m); feet 0.2 m apart at
// x = 0.
inline Scenario flatScenario(double z0 = 0.0) {
  return test::floorWithStep("flat", {Vec2(-2, -2), Vec2(2, 2)}, z0, 0.8, 0.4, Vec2(1.5, 0));
}

inline std::string robotXml() {
  return readTextFile(defaultRobotModelPath());
}

}  // namespace wos::sim::testing
