#pragma once
// Hand-made footstep plans for the walk-loop tests (no planner involved).

#include "wos/core/footstep_plan.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos_test_worlds.hpp"

namespace wos::pipeline::testing {

// A floor at z = 0 (x -2..4 m) with, optionally, a 0.08 m step whose near edge is at x = stepEdge.
inline Scenario floorScenario(double stepEdge = 100.0) {
  return test::floorWithStep("floor", {Vec2(-2, -2), Vec2(4, 2)}, 0.0, stepEdge,
                             stepEdge < 3.0 ? 2.0 : 0.0, Vec2(1.0, 0));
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
