#include <gtest/gtest.h>

#include <algorithm>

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

TEST(SwingMargin, ClearanceProfileHugsTheRiser) {
  // Toe 1 cm from a 0.08 m riser: the apex shape, which reaches max(z^a, z^b) only at mid-swing,
  // needs a high apex to clear the riser met early in the swing; the profile rises there and no
  // higher than the margin requires.
  const Scenario s = testing::floorScenario(0.6);
  const ElevationMap map = buildElevationMap(s);
  SwingMarginOptions o;
  SwingTrajectory step = stepBetween(0.465, 0.0, 0.74, 0.08, 0.0);
  const double h = safeApex(step, map, s.foot, o);
  ASSERT_GT(h, 0.0);
  const SwingHeightProfile p = clearanceProfile(step, map, s.foot, o, 20.0);
  ASSERT_FALSE(p.z.empty());
  EXPECT_NEAR(p.height(0.0), 0.0, 1e-9);
  EXPECT_NEAR(p.height(1.0), 0.08, 1e-9);
  const double top = *std::max_element(p.z.begin(), p.z.end());
  EXPECT_LT(top, 0.08 + h);
  EXPECT_LE(top, 0.08 + o.verticalMargin + 0.02);  // only the margin (and cell quantisation)
  EXPECT_GE(clearanceAlong(step, map, s.foot, &p), o.verticalMargin - 1e-9);
  // The rate is the profile's derivative.
  const double dtau = 1e-3;
  EXPECT_NEAR(p.rate(0.3), (p.height(0.3 + dtau) - p.height(0.3 - dtau)) / (2 * dtau), 0.05);
}

TEST(SwingMargin, ClearanceProfileOnFlatGroundIsTheLowestApexShape) {
  const Scenario s = testing::floorScenario();
  const ElevationMap map = buildElevationMap(s);
  SwingTrajectory step = stepBetween(0.0, 0.0, 0.3, 0.0, 0.02);
  const SwingHeightProfile p = clearanceProfile(step, map, s.foot, {}, 20.0);
  ASSERT_FALSE(p.z.empty());
  for (double tau = 0.0; tau <= 1.0; tau += 0.05) {
    EXPECT_NEAR(p.height(tau), step.atPhase(tau).position.z(), 2e-4) << tau;
  }
}

TEST(SwingMargin, NoClearanceProfileWhereTheFootCannotLiftInTime) {
  // A landing against a riser 0.3 m high would need the sole above it at touch-down.
  Scenario s = testing::floorScenario();
  Patch wall;
  wall.center = Vec2(0.43, -0.1);
  wall.size = Vec2(0.04, 0.4);
  wall.height = 0.3;
  s.patches.push_back(wall);
  const ElevationMap map = buildElevationMap(s);
  EXPECT_TRUE(
      clearanceProfile(stepBetween(0.0, 0.0, 0.28, 0.0, 0.02), map, s.foot, {}, 20.0).z.empty());
}

}  // namespace
}  // namespace wos::pipeline
