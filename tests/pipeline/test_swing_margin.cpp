#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "walk_test_util.hpp"
#include "wos/pipeline/swing_margin.hpp"

namespace wos::pipeline {
namespace {

SwingTrajectory stepBetween(double x0, double z0, double x1, double z1, double h) {
  SwingTrajectory s;
  s.from = {Foot::Right, Vec3(x0, -0.1, z0), 0.0};
  s.to = {Foot::Right, Vec3(x1, -0.1, z1), 0.0};
  s.apexHeight = h;
  return s;
}

// The lowest height of the sole above the cells it passes over, sampled densely (exact sole),
// over the cells higher than the footstep being left (first half) or reached (second half).
// With `profile`, the sole's height is the profile's instead of the trajectory's.
double clearanceAlong(const SwingTrajectory& s, const ElevationMap& map, const FootGeometry& foot,
                      const SwingHeightProfile* profile = nullptr) {
  double worst = 1e9;
  for (int k = 1; k < 400; ++k) {
    const double tau = k / 400.0;
    SwingSample q = s.atPhase(tau);
    if (profile != nullptr) q.position.z() = profile->height(tau);
    const double floorZ = tau <= 0.5 ? s.from.position.z() : s.to.position.z();
    const OrientedRect r{q.position.head<2>(), q.theta, foot.length, foot.width};
    map.forEachCellIn(r, [&](const CellIndex& c) {
      const float z = map.at(c);
      if (z > floorZ + 1e-6) {
        worst = std::min(worst, q.position.z() - z);
      }
      return true;
    });
  }
  return worst;
}

TEST(SwingMargin, FlatGroundNeedsOnlyTheMinimumApex) {
  const Scenario s = testing::floorScenario();
  const ElevationMap map = buildElevationMap(s);
  EXPECT_DOUBLE_EQ(safeApex(stepBetween(0.0, 0.0, 0.3, 0.0, 0.1), map, s.foot), 0.02);
}

TEST(SwingMargin, ClearsAStepEdgeByTheMargin) {
  // Step edge at x = 0.6 (0.08 m high): from x = 0.45 (toe 2.5 cm from the riser) to x = 0.75.
  const Scenario s = testing::floorScenario(0.6);
  const ElevationMap map = buildElevationMap(s);
  SwingMarginOptions o;
  SwingTrajectory step = stepBetween(0.45, 0.0, 0.76, 0.08, 0.0);
  const double h = safeApex(step, map, s.foot, o);
  ASSERT_GT(h, 0.0);
  step.apexHeight = h;
  // Over the edge the sole is at least the vertical margin above the step (up to the map's cell
  // quantisation, which only adds clearance).
  EXPECT_GE(clearanceAlong(step, map, s.foot), o.verticalMargin - 1e-9);
  // Without margins the apex is lower, and the exact sole still clears the step.
  SwingMarginOptions none = o;
  none.horizontalMargin = 0.0;
  none.verticalMargin = 0.0;
  const double h0 = safeApex(step, map, s.foot, none);
  ASSERT_GT(h0, 0.0);
  EXPECT_LT(h0, h);
  step.apexHeight = h0;
  EXPECT_GE(clearanceAlong(step, map, s.foot), -1e-9);
}

TEST(SwingMargin, UnknownCellsAreObstacles) {
  Scenario s = testing::floorScenario();
  ElevationMap map = buildElevationMap(s);
  map.set(map.index(Vec2(0.15, -0.1)), ElevationMap::kUnknown);
  EXPECT_LT(safeApex(stepBetween(0.0, 0.0, 0.3, 0.0, 0.1), map, s.foot), 0.0);
  // withSafeApexes keeps the plan's own apex where no safe one exists.
  FootstepPlan plan = testing::straightPlan(2, 0.3, 0.07, [](double) { return 0.0; });
  EXPECT_DOUBLE_EQ(withSafeApexes(plan, map, s.foot).steps[0].apexHeight, 0.07);
}

// The profile's time derivatives (finite differences of height(); tau in [0, 1]) [SI].
struct ProfileRates {
  double maxSpeed = 0.0, maxAcceleration = 0.0, maxJerk = 0.0;
};

ProfileRates ratesOf(const SwingHeightProfile& p, double T) {
  ProfileRates r;
  const int n = 4000;
  const double dtau = 1.0 / n;
  for (int k = 0; k <= n; ++k) {
    const double tau = k * dtau;
    r.maxSpeed = std::max(r.maxSpeed, std::abs(p.rate(tau)) / T);
    r.maxAcceleration = std::max(r.maxAcceleration, std::abs(p.curvature(tau)) / (T * T));
    if (k > 0) {
      const double jerk = (p.curvature(tau) - p.curvature(tau - dtau)) / dtau / (T * T * T);
      r.maxJerk = std::max(r.maxJerk, std::abs(jerk));
    }
  }
  return r;
}

TEST(SwingMargin, SmoothProfileHugsTheRiserWithinItsLimits) {
  // Toe 1 cm from a 0.08 m riser: the apex shape, which reaches max(z^a, z^b) only at mid-swing,
  // needs a high apex to clear the riser met early in the swing; the smooth profile rises there,
  // within its speed, acceleration and jerk bounds, and touches down at the touch-down speed.
  const Scenario s = testing::floorScenario(0.6);
  const ElevationMap map = buildElevationMap(s);
  SwingMarginOptions o;
  SwingTrajectory step = stepBetween(0.465, 0.0, 0.74, 0.08, 0.0);
  const double h = safeApex(step, map, s.foot, o);
  ASSERT_GT(h, 0.0);
  const SwingProfileLimits lim;
  // Rising 0.1 m before the toe moves on needs more than the 0.6 s single support at 0.6 m/s.
  SwingHeightProfile p;
  step.singleSupportDuration = retimedClearanceProfile(step, map, s.foot, o, lim, 2.0, p);
  ASSERT_FALSE(p.z.empty());
  EXPECT_GT(step.singleSupportDuration, 0.6);
  const double T = step.singleSupportDuration;
  EXPECT_NEAR(p.height(0.0), 0.0, 1e-9);
  EXPECT_NEAR(p.height(1.0), 0.08, 1e-9);
  // At rest at lift-off; at the touch-down speed, with no acceleration, at touch-down.
  EXPECT_NEAR(p.rate(0.0) / T, 0.0, 1e-9);
  EXPECT_NEAR(p.curvature(0.0), 0.0, 1e-9);
  EXPECT_NEAR(p.rate(1.0) / T, -lim.touchdownSpeed, 1e-6);
  EXPECT_NEAR(p.curvature(1.0), 0.0, 1e-9);
  const double top = *std::max_element(p.z.begin(), p.z.end());
  EXPECT_LT(top, 0.08 + h);
  EXPECT_GE(clearanceAlong(step, map, s.foot, &p), o.verticalMargin - 2e-3);
  // The limits hold on the interpolant, up to the interpolation between samples.
  const ProfileRates r = ratesOf(p, T);
  EXPECT_LE(r.maxSpeed, 1.05 * lim.maxSpeed);
  EXPECT_LE(r.maxAcceleration, 1.5 * lim.maxAcceleration);
  EXPECT_LT(r.maxJerk, 1e5);  // finite: the interpolant is C2 (no velocity or acceleration step)
  // The descent over the touch-down phase never exceeds the touch-down speed.
  for (double tau = 1.0 - lim.touchdownPhase + 0.01; tau <= 1.0; tau += 0.002) {
    EXPECT_GE(p.rate(tau) / T, -1.1 * lim.touchdownSpeed) << tau;
  }
  // The rate is the profile's derivative.
  const double dtau = 1e-4;
  EXPECT_NEAR(p.rate(0.3), (p.height(0.3 + dtau) - p.height(0.3 - dtau)) / (2 * dtau), 1e-3);
}

TEST(SwingMargin, SmoothProfileIsContinuousInVelocityAndAcceleration) {
  const Scenario s = testing::floorScenario();
  const ElevationMap map = buildElevationMap(s);
  SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.02);
  step.singleSupportDuration = 1.2;  // 0.6 s is too short for the touch-down phase's limits
  const SwingHeightProfile p = smoothClearanceProfile(step, map, s.foot, {}, {});
  ASSERT_FALSE(p.z.empty());
  // Across every knot the rate and the curvature agree from both sides.
  const std::size_t n = p.z.size() - 1;
  for (std::size_t k = 1; k < n; ++k) {
    const double tau = static_cast<double>(k) / n, e = 1e-9;
    EXPECT_NEAR(p.rate(tau - e), p.rate(tau + e), 1e-5) << k;
    EXPECT_NEAR(p.curvature(tau - e), p.curvature(tau + e), 1e-3) << k;
  }
  // It lifts by at least h_min while the foot moves and never dips below the floor.
  const double end = 1.0 - SwingTrajectory::kVerticalPhase - SwingProfileLimits{}.touchdownPhase;
  for (double tau = 0.15; tau <= end; tau += 0.01) EXPECT_GE(p.height(tau), 0.02 - 1e-6);
  for (double tau = 0.0; tau <= 1.0; tau += 0.01) EXPECT_GE(p.height(tau), -1e-9);
}

TEST(SwingMargin, LiftTapersBeforeTheLandingSoAFlatStepKeepsItsSingleSupport) {
  // A 0.3 m step on flat ground in the plan's 0.6 s: holding h_min (2 cm) until the final
  // vertical descent, then descending no faster than 0.05 m/s over the last 10 %, does not fit
  // (the retiming lengthens such steps to 0.96 s); with the lift tapering to 0 over the last
  // 3 cm of the toe's travel (landingLiftRamp) it does, and the sole keeps that tapered lift.
  const Scenario s = testing::floorScenario();
  const ElevationMap map = buildElevationMap(s);
  const SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.02);
  const SwingProfileLimits held;  // the default: no taper
  ASSERT_EQ(held.landingLiftRamp, 0.0);
  EXPECT_TRUE(smoothClearanceProfile(step, map, s.foot, {}, held).z.empty());
  SwingHeightProfile q;
  EXPECT_GT(retimedClearanceProfile(step, map, s.foot, {}, held, 1.5, q), 0.9);
  SwingProfileLimits lim;
  lim.landingLiftRamp = 0.03;
  const SwingHeightProfile p = smoothClearanceProfile(step, map, s.foot, {}, lim);
  ASSERT_FALSE(p.z.empty());
  const double tv = SwingTrajectory::kVerticalPhase;
  int tapered = 0;
  for (double tau = tv; tau <= 1.0 - tv; tau += 0.01) {
    const double left = 0.3 * (1.0 - SwingTrajectory::horizontalProgress(tau));
    const double lift = tau <= 0.5 ? 0.02 : 0.02 * std::min(1.0, left / lim.landingLiftRamp);
    if (lift < 0.02 - 1e-9) ++tapered;
    EXPECT_GE(p.height(tau), lift - 1e-6) << tau;
  }
  EXPECT_GT(tapered, 0);
  // Still at rest at lift-off and at the touch-down speed at touch-down, within the limits.
  const double T = step.singleSupportDuration;
  EXPECT_NEAR(p.rate(0.0) / T, 0.0, 1e-9);
  EXPECT_NEAR(p.rate(1.0) / T, -lim.touchdownSpeed, 1e-6);
  const ProfileRates r = ratesOf(p, T);
  EXPECT_LE(r.maxSpeed, 1.05 * lim.maxSpeed);
  EXPECT_LE(r.maxAcceleration, 1.5 * lim.maxAcceleration);
  for (double tau = 1.0 - lim.touchdownPhase + 0.01; tau <= 1.0; tau += 0.002)
    EXPECT_GE(p.rate(tau) / T, -1.1 * lim.touchdownSpeed) << tau;
}

TEST(SwingMargin, RetimingLengthensASwingTheLimitsCannotFitInItsTime) {
  // Up 0.16 m with the toe near the riser: at a 0.2 m/s speed bound the rise needs more than 0.6 s.
  Scenario s = testing::floorScenario();
  Patch tread;
  tread.center = Vec2(0.8, -0.1);
  tread.size = Vec2(0.6, 0.6);
  tread.height = 0.16;
  s.patches.push_back(tread);
  const ElevationMap map = buildElevationMap(s);
  SwingTrajectory step = stepBetween(0.33, 0.0, 0.7, 0.16, 0.02);
  SwingProfileLimits lim;
  lim.maxSpeed = 0.4;
  ASSERT_TRUE(smoothClearanceProfile(step, map, s.foot, {}, lim).z.empty());
  SwingHeightProfile p;
  const double T = retimedClearanceProfile(step, map, s.foot, {}, lim, 2.0, p);
  EXPECT_GT(T, 0.6);
  EXPECT_LE(T, 2.0);
  ASSERT_FALSE(p.z.empty());
  SwingTrajectory retimed = step;
  retimed.singleSupportDuration = T;
  EXPECT_LE(ratesOf(p, T).maxSpeed, 1.05 * lim.maxSpeed);
  EXPECT_GE(clearanceAlong(retimed, map, s.foot, &p), SwingMarginOptions{}.verticalMargin - 2e-3);
  // Nothing fits within a cap below the need: no profile, the step's own duration.
  SwingHeightProfile none;
  EXPECT_DOUBLE_EQ(retimedClearanceProfile(step, map, s.foot, {}, lim, 0.62, none), 0.6);
  EXPECT_TRUE(none.z.empty());
}

TEST(SwingMargin, OverUnknownCellsTheSmoothProfileStaysAboveThePlannedSwing) {
  // A flat step whose sweep covers unknown cells mid-way: the profile exists, within its limits,
  // and where those cells are it is at least as high as the step's own (checked) swing.
  Scenario s = testing::floorScenario();
  ElevationMap map = buildElevationMap(s);
  for (double x = 0.14; x <= 0.16; x += 0.01)
    for (double y = -0.16; y <= -0.04; y += 0.01)
      map.set(map.index(Vec2(x, y)), ElevationMap::kUnknown);
  SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.08);
  step.singleSupportDuration = 1.2;
  const SwingHeightProfile known =
      smoothClearanceProfile(step, buildElevationMap(s), s.foot, {}, {});
  const SwingHeightProfile p = smoothClearanceProfile(step, map, s.foot, {}, {});
  ASSERT_FALSE(p.z.empty());
  ASSERT_FALSE(known.z.empty());
  const ProfileRates r = ratesOf(p, step.singleSupportDuration);
  EXPECT_LE(r.maxSpeed, SwingProfileLimits{}.maxSpeed * 1.05);
  const std::vector<double> need = requiredSoleHeights(step, map, s.foot, {}, 100);
  int unknownSamples = 0;
  for (int k = 0; k <= 100; ++k) {
    if (!(std::isinf(need[static_cast<std::size_t>(k)]) && need[static_cast<std::size_t>(k)] > 0))
      continue;
    ++unknownSamples;
    const double tau = k / 100.0;
    EXPECT_GE(p.height(tau), step.atPhase(tau).position.z() - 1e-6) << tau;
  }
  EXPECT_GT(unknownSamples, 0);
  // Higher than over the known floor, where h_min is enough.
  EXPECT_GT(p.height(0.5), known.height(0.5) + 0.02);
}

TEST(SwingMargin, ALiftOffBesideAHigherRiserRisesBeforeItMoves) {
  // The lift-off footprint's heel overlaps the top cell of a riser 0.1 m high behind it (R1 lets
  // the sole touch it). While the sole only rises it cannot strike that riser: the profile rises
  // during the vertical phase and clears the riser once the foot moves (without that rule the
  // riser was an obstacle from the first sample on, no profile existed at any T_ss and the step
  // swung with its apex shape). On in the on-line walk (SwingMarginOptions::verticalPhasesFree).
  Scenario s = testing::floorScenario();
  const double heel = -0.5 * s.foot.length;
  Patch riser;
  riser.center = Vec2(heel + 0.005 - 0.2, -0.1);
  riser.size = Vec2(0.4, 0.6);
  riser.height = 0.1;
  s.patches.push_back(riser);
  const ElevationMap map = buildElevationMap(s);
  ASSERT_NEAR(map.at(map.index(Vec2(heel + 0.001, -0.1))), 0.1, 1e-6);  // under the heel
  SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.05);
  step.singleSupportDuration = 2.5;
  SwingMarginOptions online;
  online.verticalPhasesFree = true;
  EXPECT_TRUE(smoothClearanceProfile(step, map, s.foot, {}, {}).z.empty());  // off-line's rule
  const SwingHeightProfile p = smoothClearanceProfile(step, map, s.foot, online, {});
  ASSERT_FALSE(p.z.empty());
  EXPECT_LE(ratesOf(p, step.singleSupportDuration).maxSpeed, SwingProfileLimits{}.maxSpeed * 1.05);
  const double tv = SwingTrajectory::kVerticalPhase;
  EXPECT_NEAR(p.height(0.0), 0.0, 1e-9);
  EXPECT_GE(p.height(tv + 0.01), 0.1 + SwingMarginOptions{}.verticalMargin - 1e-6);
}

TEST(SwingMargin, ATreadsOwnNoisyCellsAreNotObstaclesWithTheFloorTolerance) {
  // An on-line map's tread: cells under the landing 5 mm above the footstep's height. Exact
  // (1e-6) they are obstacles the sole must clear by the vertical margin until it lands; with
  // the sensor-based planner's z-bar as the floor tolerance they are the tread itself.
  Scenario s = testing::floorScenario();
  ElevationMap map = buildElevationMap(s);
  for (double x = 0.2; x <= 0.4; x += 0.01)
    for (double y = -0.16; y <= -0.04; y += 0.01) map.set(map.index(Vec2(x, y)), 0.005f);
  const SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.05);
  SwingMarginOptions exact, noisy;
  noisy.floorTolerance = 0.02;
  const std::vector<double> a = requiredSoleHeights(step, map, s.foot, exact, 100);
  const std::vector<double> b = requiredSoleHeights(step, map, s.foot, noisy, 100);
  EXPECT_NEAR(a[90], 0.005 + exact.verticalMargin, 1e-6);
  EXPECT_TRUE(std::isinf(b[90]) && b[90] < 0);
}

TEST(SwingMargin, NoSmoothProfileWhereTheFootCannotLiftInTime) {
  // A landing against a riser 0.3 m high would need the sole above it at touch-down.
  Scenario s = testing::floorScenario();
  Patch wall;
  wall.center = Vec2(0.43, -0.1);
  wall.size = Vec2(0.04, 0.4);
  wall.height = 0.3;
  s.patches.push_back(wall);
  const ElevationMap map = buildElevationMap(s);
  EXPECT_TRUE(smoothClearanceProfile(stepBetween(0.0, 0.0, 0.28, 0.0, 0.02), map, s.foot, {}, {})
                  .z.empty());
}

}  // namespace
}  // namespace wos::pipeline
