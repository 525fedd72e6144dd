#include <gtest/gtest.h>

#include <cmath>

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
  // The apex: h above the higher footstep, at mid-swing.
  EXPECT_NEAR(s.atPhase(0.5).position.z(), 0.08 + 0.1, 1e-12);
  for (double tau = 0.0; tau <= 1.0; tau += 0.01) {
    EXPECT_LE(s.atPhase(tau).position.z(), 0.18 + 1e-12) << tau;
  }
  EXPECT_NEAR(s.at(0.6).theta, 0.5, 1e-12);
}

TEST(SwingTrajectory, LiftsOffAndTouchesDownVertically) {
  const SwingTrajectory s = sample();
  const double v = SwingTrajectory::kVerticalPhase;
  for (double tau = 0.0; tau <= v; tau += v / 10) {
    const SwingSample a = s.atPhase(tau), b = s.atPhase(1.0 - tau);
    EXPECT_NEAR((a.position.head<2>() - s.from.position.head<2>()).norm(), 0.0, 1e-12) << tau;
    EXPECT_NEAR(a.theta, s.from.theta, 1e-12);
    EXPECT_NEAR((b.position.head<2>() - s.to.position.head<2>()).norm(), 0.0, 1e-12) << tau;
    EXPECT_NEAR(b.theta, s.to.theta, 1e-12);
  }
  // Already risen by s(2 tau_v) = 16 % of the lift (to z_top = 0.18 m) when the horizontal motion
  // starts; still 16 % of the descent above the landing when it ends.
  EXPECT_NEAR(s.atPhase(v).position.z(), 0.18 * quinticScaling(2 * v).s, 1e-12);
  EXPECT_NEAR(s.atPhase(1.0 - v).position.z(), 0.08 + 0.10 * quinticScaling(2 * v).s, 1e-12);
  EXPECT_GT(s.atPhase(v).position.z(), 0.028);
}

TEST(SwingTrajectory, HeightIsLinearInTheApex) {
  SwingTrajectory s = sample();
  for (double h : {0.0, 0.05, 0.24}) {
    s.apexHeight = h;
    for (double tau = 0.0; tau <= 1.0; tau += 0.05) {
      const double za = s.from.position.z(), zb = s.to.position.z();
      EXPECT_NEAR(s.atPhase(tau).position.z(),
                  SwingTrajectory::base(tau, za, zb) + h * SwingTrajectory::bump(tau), 1e-12);
      const Vec3 p = s.from.position +
                     SwingTrajectory::horizontalProgress(tau) * (s.to.position - s.from.position);
      EXPECT_NEAR((s.atPhase(tau).position.head<2>() - p.head<2>()).norm(), 0.0, 1e-12);
    }
  }
}

// The former shape: p_xy, theta along s(tau), z = za + s(tau) dz + h 64 tau^3 (1 - tau)^3.
// At every horizontal progress the current sole is at least as high, so the planner's swept-volume
// checks made with the former shape stay sound.
TEST(SwingTrajectory, IsConservativeWithRespectToTheFormerShape) {
  for (double dz : {-0.16, -0.08, 0.0, 0.08, 0.16}) {
    for (double h : {0.0, 0.02, 0.1, 0.24}) {
      SwingTrajectory s = sample();
      s.to.position.z() = s.from.position.z() + dz;
      s.apexHeight = h;
      for (double tauOld = 0.0; tauOld <= 1.0; tauOld += 0.002) {
        const double p = quinticScaling(tauOld).s;
        const double u = 1.0 - tauOld;
        const double zOld = s.from.position.z() + p * dz + h * 64 * std::pow(tauOld * u, 3);
        // The phase at which the current shape has the same horizontal progress p (bisection).
        double lo = 0.0, hi = 1.0;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi);
          (SwingTrajectory::horizontalProgress(mid) < p ? lo : hi) = mid;
        }
        // Where sigma is flat (vertical phases) any phase with this progress will do: take the
        // lowest of the interval's ends.
        double zNew = s.atPhase(0.5 * (lo + hi)).position.z();
        if (p <= 0.0) zNew = s.from.position.z();
        if (p >= 1.0) zNew = s.to.position.z();
        EXPECT_GE(zNew, zOld - 1e-9) << "dz " << dz << " h " << h << " tau " << tauOld;
      }
    }
  }
}

TEST(SwingTrajectory, DerivativesMatchFiniteDifferences) {
  const SwingTrajectory s = sample();
  const double h = 1e-6;
  for (double t = 0.005; t < 0.6; t += 0.01) {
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
