// The strict definition of a good walk (pipeline::WalkQualityMonitor) on synthetic signals whose
// figures are known.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "wos/pipeline/walk_quality.hpp"
#include "wos_test_alloc.hpp"

namespace wos::pipeline {
namespace {

constexpr double kWeight = 400.0;  // [N]
constexpr double kDt = 0.001;      // [s]

struct Joints {
  std::vector<double> torque{0.0, 0.0}, limit{100.0, 50.0}, speed{0.0, 0.0}, speedLimit{5.0, 2.0};
};

WalkQualitySample standing(const Joints& j) {
  WalkQualitySample s;
  s.dt = kDt;
  s.footForceZ = {0.5 * kWeight, 0.5 * kWeight};
  s.supportNormal = s.footForceZ;
  s.solePosition = {Vec3(0, 0.1, 0), Vec3(0, -0.1, 0)};
  s.frictionRatio = 0.05;
  s.joints = 2;
  s.appliedTorque = j.torque.data();
  s.torqueLimit = j.limit.data();
  s.jointSpeed = j.speed.data();
  s.speedLimit = j.speedLimit.data();
  return s;
}

std::vector<std::string> names() {
  return {"KNEE", "ANKLE"};
}

TEST(WalkQuality, StandingStillPassesWithZeroFigures) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  for (int k = 0; k < 1000; ++k) m.add(standing(j));
  const WalkQuality q = m.result();
  EXPECT_TRUE(q.passed) << (q.failures.empty() ? "" : q.failures.front());
  EXPECT_EQ(q.flights, 0);
  EXPECT_EQ(q.stances, 2);
  EXPECT_DOUBLE_EQ(q.maxSlip, 0.0);
  EXPECT_NEAR(q.peakNormalForce, 0.5, 1e-12);
  EXPECT_NEAR(q.frictionP50, 0.05, 1e-3);
  EXPECT_NEAR(q.frictionP99, 0.05, 1e-3);
}

TEST(WalkQuality, AFlightIsCountedOnlyBeyondItsMinimumDuration) {
  Joints j;
  for (const int unloadedSteps : {15, 25}) {
    WalkQualityMonitor m(kWeight, names());
    for (int k = 0; k < 100; ++k) m.add(standing(j));
    WalkQualitySample air = standing(j);
    air.footForceZ = {0.04 * kWeight, 0.0};  // both below 5 %
    air.supportNormal = air.footForceZ;
    air.frictionRatio = -1.0;
    for (int k = 0; k < unloadedSteps; ++k) m.add(air);
    for (int k = 0; k < 100; ++k) m.add(standing(j));
    const WalkQuality q = m.result();
    EXPECT_NEAR(q.longestFlight, unloadedSteps * kDt, 1e-9);
    EXPECT_EQ(q.flights, unloadedSteps > 20 ? 1 : 0) << unloadedSteps;
    EXPECT_EQ(q.passed, unloadedSteps <= 20);
  }
}

TEST(WalkQuality, BothFeetUnloadedDuringAPlannedFlightPhaseIsNoFlight) {
  // No foot in support by the plan (not a phase of walking, but the definition must say so).
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  WalkQualitySample s = standing(j);
  s.plannedSupport = {false, false};
  s.footForceZ = {0.0, 0.0};
  for (int k = 0; k < 100; ++k) m.add(s);
  EXPECT_EQ(m.result().flights, 0);
}

TEST(WalkQuality, SlipIsThePathOfALoadedSupportingSole) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  // Left foot slides 3 mm forward and back (path 6 mm) while loaded; the right stays.
  for (int k = 0; k <= 600; ++k) {
    WalkQualitySample s = standing(j);
    const double x = k <= 300 ? 1e-5 * k : 1e-5 * (600 - k);
    s.solePosition[0] = Vec3(x, 0.1, 0.0);
    m.add(s);
  }
  // Then the left foot unloads (swing: motion is not slip) and lands again.
  for (int k = 0; k < 100; ++k) {
    WalkQualitySample s = standing(j);
    s.plannedSupport[0] = false;
    s.footForceZ = {0.0, kWeight};
    s.supportNormal = s.footForceZ;
    s.solePosition[0] = Vec3(0.01 * k, 0.1, 0.05);
    m.add(s);
  }
  for (int k = 0; k < 100; ++k) m.add(standing(j));
  const WalkQuality q = m.result();
  EXPECT_EQ(q.stances, 3);  // left twice, right once (still open)
  EXPECT_NEAR(q.maxSlip, 0.006, 1e-9);
  EXPECT_NEAR(q.medianSlip, 0.0, 1e-12);
  EXPECT_FALSE(q.passed);
  ASSERT_FALSE(q.failures.empty());
  EXPECT_NE(q.failures.front().find("slip"), std::string::npos);
}

TEST(WalkQuality, LightlyLoadedMotionIsNotStanceSlip) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  for (int k = 0; k < 500; ++k) {
    WalkQualitySample s = standing(j);
    s.footForceZ = {0.1 * kWeight, 0.9 * kWeight};  // below the 20 % "loaded" share
    s.supportNormal = s.footForceZ;
    s.solePosition[0] = Vec3(1e-4 * k, 0.1, 0.0);
    m.add(s);
  }
  EXPECT_NEAR(m.result().maxSlip, 0.0, 1e-12);
}

TEST(WalkQuality, PeakForceFrictionPercentilesAndRisers) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  for (int k = 0; k < 1000; ++k) {
    WalkQualitySample s = standing(j);
    s.frictionRatio = k < 980 ? 0.1 : 0.6;  // 2 % of the samples high
    if (k == 500) s.footForceZ[1] = 2.0 * kWeight;
    if (k >= 700 && k < 710) s.riserForce = 50.0;
    if (k == 800) s.riserForce = 15.0;  // below the 20 N limit
    m.add(s);
  }
  const WalkQuality q = m.result();
  EXPECT_NEAR(q.peakNormalForce, 2.0, 1e-12);
  EXPECT_NEAR(q.peakNormalForceTime, 501 * kDt, 1e-9);  // the end of sample 500's step
  EXPECT_NEAR(q.frictionP50, 0.1, 1e-3);
  EXPECT_NEAR(q.frictionP99, 0.6, 1e-3);
  EXPECT_NEAR(q.frictionMax, 0.6, 1e-12);
  EXPECT_NEAR(q.maxRiserForce, 50.0, 1e-12);
  EXPECT_NEAR(q.riserTime, 10 * kDt, 1e-12);
  EXPECT_FALSE(q.passed);
  EXPECT_EQ(q.failures.size(), 3u);  // force, friction, riser
}

TEST(WalkQuality, TorqueAndSpeedAgainstTheirLimits) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  for (int k = 0; k < 100; ++k) {
    j.torque = {k < 10 ? 100.0 : 20.0, -10.0};  // at the knee's limit for 10 steps
    j.speed = {1.0, k == 50 ? -2.5 : 0.5};      // the ankle 1.25 x its limit once
    m.add(standing(j));
  }
  const WalkQuality q = m.result();
  EXPECT_NEAR(q.maxTorqueRatio, 1.0, 1e-12);
  EXPECT_EQ(q.maxTorqueJoint, "KNEE");
  EXPECT_NEAR(q.saturationTime, 10 * kDt, 1e-12);
  EXPECT_NEAR(q.maxSpeedRatio, 1.25, 1e-12);
  EXPECT_EQ(q.maxSpeedJoint, "ANKLE");
  EXPECT_NEAR(q.overSpeedTime, kDt, 1e-12);
  // The last sample's peaks: the knee at 20 / 100, the ankle at 0.5 / 2.
  EXPECT_NEAR(m.lastTorqueRatio(), 0.2, 1e-12);
  EXPECT_NEAR(m.lastSpeedRatio(), 0.25, 1e-12);
  // Saturation is not a failure; a torque above the limit and an overspeed are.
  ASSERT_EQ(q.failures.size(), 1u);
  EXPECT_NE(q.failures.front().find("speed"), std::string::npos);
  j.torque = {120.0, 0.0};
  j.speed = {0.0, 0.0};
  m.add(standing(j));
  EXPECT_NEAR(m.result().maxTorqueRatio, 1.2, 1e-12);
  EXPECT_EQ(m.result().failures.size(), 2u);
}

TEST(WalkQuality, AddAllocatesNothing) {
  Joints j;
  WalkQualityMonitor m(kWeight, names());
  m.add(standing(j));
  test::AllocationScope scope;
  for (int k = 0; k < 2000; ++k) {
    WalkQualitySample s = standing(j);
    if (k % 200 < 100) {
      s.plannedSupport[0] = false;
      s.footForceZ[0] = 0.0;
      s.supportNormal[0] = 0.0;
    }
    m.add(s);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GE(m.result().stances, 10);
}

}  // namespace
}  // namespace wos::pipeline
