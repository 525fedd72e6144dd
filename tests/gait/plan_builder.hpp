#pragma once
/// @file plan_builder.hpp
/// Synthetic timed footstep plans for the gait tests and benchmarks: straight walking, turning,
/// stairs, and a demanding variant that makes the box and velocity constraints active.

#include <cmath>
#include <vector>

#include "wos/core/angles.hpp"
#include "wos/core/footstep_plan.hpp"
#include "wos/gait/gait_params.hpp"

namespace wos::gait::test {

/// One step: where the swing foot lands relative to the support foot.
struct StepSpec {
  double forward = 0.0;  ///< along the support foot [m]
  double dtheta = 0.0;   ///< yaw change relative to the support foot [rad]
  double dz = 0.0;       ///< height change relative to the support foot [m]
  double lateral = 0.2;  ///< distance between the feet across the support foot [m]
};

/// Builds a plan from an initial stance at the origin (left foot swings first) and step specs.
inline FootstepPlan makePlan(const std::vector<StepSpec>& specs, double apex = 0.06,
                             double yaw0 = 0.0, Vec3 origin = Vec3::Zero()) {
  FootstepPlan plan;
  const Vec3 side(-std::sin(yaw0), std::cos(yaw0), 0.0);
  plan.footsteps.push_back({Foot::Left, origin + 0.1 * side, yaw0});
  plan.footsteps.push_back({Foot::Right, origin - 0.1 * side, yaw0});
  for (const StepSpec& s : specs) {
    const Footstep& sup = plan.footsteps.back();
    const Footstep& swg = plan.footsteps[plan.footsteps.size() - 2];
    const double sign = swg.foot == Foot::Left ? 1.0 : -1.0;
    const double c = std::cos(sup.theta), sn = std::sin(sup.theta);
    Footstep f;
    f.foot = swg.foot;
    f.theta = wrapAngle(sup.theta + s.dtheta);
    f.position = sup.position + Vec3(c * s.forward - sn * sign * s.lateral,
                                     sn * s.forward + c * sign * s.lateral, s.dz);
    SwingTrajectory phi;
    phi.from = swg;
    phi.to = f;
    phi.apexHeight = apex + std::max(0.0, f.position.z() - swg.position.z());
    plan.footsteps.push_back(f);
    plan.steps.push_back(phi);
  }
  return plan;
}

/// Straight walking: n steps of the given length, then one step to bring the feet together.
inline FootstepPlan straightPlan(int n, double length) {
  std::vector<StepSpec> s(static_cast<std::size_t>(n), StepSpec{length, 0.0, 0.0});
  s.push_back({0.0, 0.0, 0.0});
  return makePlan(s);
}

/// Turning while walking: every step turns by dtheta.
inline FootstepPlan turningPlan(int n, double length, double dtheta) {
  std::vector<StepSpec> s;
  for (int i = 0; i < n; ++i) s.push_back({length, dtheta, 0.0});
  s.push_back({0.0, 0.0, 0.0});
  return makePlan(s);
}

/// A staircase: two flat steps, `stairs` steps each `rise` higher (negative: down), two flat steps
/// on the landing and the feet brought together.
inline FootstepPlan stairsPlan(int stairs, double rise, double tread = 0.25) {
  std::vector<StepSpec> s{{0.1, 0.0, 0.0}, {0.2, 0.0, 0.0}};
  for (int i = 0; i < stairs; ++i) s.push_back({tread, 0.0, rise});
  s.push_back({tread, 0.0, 0.0});
  s.push_back({0.15, 0.0, 0.0});
  s.push_back({0.0, 0.0, 0.0});
  return makePlan(s);
}

/// The rests of `plan` as the on-line case hands them over: element j-1 holds f^j.. and phi^j..
/// (the plan from the stance at the start of step j + 1 on), for j = 1..n-3.
inline std::vector<FootstepPlan> planRests(const FootstepPlan& plan) {
  std::vector<FootstepPlan> rests;
  for (std::size_t j = 1; j < plan.stepCount(); ++j) {
    FootstepPlan rest;
    rest.footsteps.assign(plan.footsteps.begin() + static_cast<long>(j), plan.footsteps.end());
    rest.steps.assign(plan.steps.begin() + static_cast<long>(j), plan.steps.end());
    rests.push_back(rest);
  }
  return rests;
}

/// Demanding gait parameters: a small box, little weight on the box centre and a low ZMP velocity
/// limit, so that box and velocity constraints become active.
inline GaitParams tightParams() {
  GaitParams p;
  p.boxSize = Vec3(0.02, 0.02, 0.02);
  p.beta = 5.0;
  p.zmpVelocityLimit = 1.0;
  return p;
}

/// A demanding plan for tightParams(): up four 0.12 m stairs with long strides and quick double
/// supports.
inline FootstepPlan tightPlan() {
  FootstepPlan plan = stairsPlan(4, 0.12, 0.25);
  for (SwingTrajectory& s : plan.steps) {
    s.singleSupportDuration = 0.5;
    s.doubleSupportDuration = 0.35;
  }
  return plan;
}

}  // namespace wos::gait::test
