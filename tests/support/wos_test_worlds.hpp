#pragma once
/// @file wos_test_worlds.hpp
/// Small hand-made worlds shared by the sim and pipeline tests.

#include <string>

#include "wos/terrain/scenario.hpp"

namespace wos::test {

/// A rectangular floor at height z0 [m] covering `bounds`, with one 0.08 m step across the whole
/// floor from x = stepEdge to stepEdge + stepDepth [m] (none if stepDepth <= 0); the feet stand at
/// (0, +-0.1) with yaw 0, the right foot swings first; the goal disc has radius 0.5 m.
inline Scenario floorWithStep(const std::string& name, const Bounds& bounds, double z0,
                              double stepEdge, double stepDepth, const Vec2& goal) {
  Scenario s;
  s.name = name;
  s.bounds = bounds;
  Patch floor;
  floor.center = 0.5 * (bounds.min + bounds.max);
  floor.size = bounds.max - bounds.min;
  floor.height = z0;
  s.patches.push_back(floor);
  if (stepDepth > 0.0) {
    Patch step;
    step.center = Vec2(stepEdge + 0.5 * stepDepth, floor.center.y());
    step.size = Vec2(stepDepth, floor.size.y());
    step.height = z0 + 0.08;
    s.patches.push_back(step);
  }
  s.startLeft = {Vec2(0, 0.1), 0.0};
  s.startRight = {Vec2(0, -0.1), 0.0};
  s.startSwing = Foot::Right;
  s.goal = {goal, 0.5};
  return s;
}

}  // namespace wos::test
