#include <gtest/gtest.h>

#include "wos/core/footstep_plan.hpp"

using namespace wos;

namespace {
SwingTrajectory sample() {
  SwingTrajectory s;
  s.from = {Foot::Left, Vec3(0.0, 0.1, 0.0), 0.1};
  s.to = {Foot::Left, Vec3(0.3, 0.2, 0.08), 0.5};
  s.apexHeight = 0.1;
  return s;
}
}  // namespace

TEST(SwingTrajectory, EndpointsAndApex) {
  const SwingTrajectory s = sample();
  EXPECT_TRUE(s.at(0.0).position.isApprox(s.from.position));
  EXPECT_TRUE(s.at(0.6).position.isApprox(s.to.position));
  EXPECT_TRUE(s.at(0.9).position.isApprox(s.to.position));
  EXPECT_NEAR(s.at(0.0).velocity.norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.at(0.6).velocity.norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.at(0.6).acceleration.norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.atPhase(0.5).position.z(), 0.04 + 0.1, 1e-12);
  EXPECT_NEAR(s.at(0.6).theta, 0.5, 1e-12);
}

TEST(SwingTrajectory, DerivativesMatchFiniteDifferences) {
  const SwingTrajectory s = sample();
  const double h = 1e-6;
  for (double t = 0.01; t < 0.59; t += 0.05) {
    const SwingSample a = s.at(t - h), b = s.at(t + h), c = s.at(t);
    EXPECT_TRUE(((b.position - a.position) / (2 * h)).isApprox(c.velocity, 1e-6)) << t;
    EXPECT_TRUE(((b.velocity - a.velocity) / (2 * h)).isApprox(c.acceleration, 1e-5)) << t;
    EXPECT_NEAR((b.theta - a.theta) / (2 * h), c.thetaRate, 1e-6);
  }
}

TEST(FootstepPlan, ValidateAndTiming) {
  FootstepPlan p;
  p.footsteps = {{Foot::Left, Vec3(0, 0.1, 0), 0},
                 {Foot::Right, Vec3(0, -0.1, 0), 0},
                 {Foot::Left, Vec3(0.2, 0.1, 0), 0}};
  SwingTrajectory s;
  s.from = p.footsteps[0];
  s.to = p.footsteps[2];
  p.steps = {s};
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.duration(), 1.0);
  EXPECT_DOUBLE_EQ(p.startTime(1), 0.0);
  p.footsteps[2].foot = Foot::Right;
  EXPECT_NE(p.validate(), "");
}
