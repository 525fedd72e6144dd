#pragma once
// Hand-made footstep plans for the walk-loop tests (no planner involved).

#include "wos/core/footstep_plan.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::pipeline::testing {

// A floor at z = 0 with, optionally, a 0.08 m step whose near edge is at x = stepEdge.
inline Scenario floorScenario(double stepEdge = 100.0) {
  Scenario s;
  s.name = "floor";
  s.bounds = {Vec2(-2, -2), Vec2(4, 2)};
  Patch floor;
  floor.center = Vec2(1, 0);
  floor.size = Vec2(6, 4);
  s.patches.push_back(floor);
  if (stepEdge < 3.0) {
    Patch step;
    step.center = Vec2(stepEdge + 1.0, 0);
    step.size = Vec2(2.0, 4);
    step.height = 0.08;
    s.patches.push_back(step);
  }
  s.startLeft = {Vec2(0, 0.1), 0.0};
  s.startRight = {Vec2(0, -0.1), 0.0};
  s.goal = {Vec2(1.0, 0), 0.5};
  return s;
}

// Footsteps alternating right/left from the stance (0, +-0.1), advancing `stride` per footstep;
// z from `height(x)`.
template <typename HeightFn>
FootstepPlan straightPlan(int steps, double stride, double apex, HeightFn height) {
  FootstepPlan plan;
  Footstep f;
  f.foot = Foot::Right;
  f.position = Vec3(0, -0.1, height(0.0));
  plan.footsteps.push_back(f);
  f.foot = Foot::Left;
  f.position = Vec3(0, 0.1, height(0.0));
  plan.footsteps.push_back(f);
  for (int j = 0; j < steps; ++j) {
    const Footstep& from = plan.footsteps[plan.footsteps.size() - 2];
    Footstep to = from;
    // The last step brings the feet side by side.
    const double x = j + 1 == steps ? plan.footsteps.back().position.x()
                                    : plan.footsteps.back().position.x() + stride;
    to.position = Vec3(x, from.position.y(), height(x));
    SwingTrajectory swing;
    swing.from = from;
    swing.to = to;
    swing.apexHeight = apex;
    plan.footsteps.push_back(to);
    plan.steps.push_back(swing);
  }
  return plan;
}

}  // namespace wos::pipeline::testing
