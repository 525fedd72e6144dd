// Foot damping control (control/foot_damping.hpp): the admittance law, its bound, the levelling of
// a sole in the air, and the reference moment of a CoP.
#include <gtest/gtest.h>

#include "wos/control/foot_damping.hpp"

namespace wos::control {
namespace {

constexpr double kDt = 0.002;  // [s]

TEST(FootDamping, ReferenceMomentOfACop) {
  // CoP 5 cm ahead of and 2 cm left of the sole centre under 400 N: the ground pushes the toe
  // up (negative pitch moment) and the left edge up (positive roll moment).
  const Vec2 m = FootDamping::referenceMoment(Vec2(0.05, 0.02), 400.0);
  EXPECT_DOUBLE_EQ(m.x(), 8.0);
  EXPECT_DOUBLE_EQ(m.y(), -20.0);
}

TEST(FootDamping, NoExcessMomentNoOffset) {
  FootDamping d;
  for (int k = 0; k < 1000; ++k) d.updateLoaded(0, Vec2(3.0, -7.0), Vec2(3.0, -7.0), kDt);
  EXPECT_EQ(d.offset(0), Vec2::Zero());
  EXPECT_EQ(d.offset(1), Vec2::Zero());
}

TEST(FootDamping, YieldsToAnExcessMomentUpToTheRecoveryEquilibrium) {
  FootDampingSettings s;
  s.rollDamping = 100.0;
  s.pitchDamping = 200.0;
  s.recoveryTime = 0.5;
  FootDamping d(s);
  const Vec2 excess(2.0, -4.0);  // [N m]
  d.updateLoaded(1, excess, Vec2::Zero(), kDt);
  // First step: rate = excess / D, in the direction of the moment.
  EXPECT_NEAR(d.rate(1).x(), 0.02, 1e-12);
  EXPECT_NEAR(d.rate(1).y(), -0.02, 1e-12);
  for (int k = 0; k < 5000; ++k) d.updateLoaded(1, excess, Vec2::Zero(), kDt);
  // Equilibrium: delta = T excess / D.
  EXPECT_NEAR(d.offset(1).x(), 0.5 * 2.0 / 100.0, 1e-6);
  EXPECT_NEAR(d.offset(1).y(), -0.5 * 4.0 / 200.0, 1e-6);
  EXPECT_EQ(d.offset(0), Vec2::Zero());  // the other foot is untouched
}

TEST(FootDamping, OffsetIsBounded) {
  FootDampingSettings s;
  s.maxOffset = 0.05;
  FootDamping d(s);
  for (int k = 0; k < 5000; ++k) d.updateLoaded(0, Vec2(500.0, -500.0), Vec2::Zero(), kDt);
  EXPECT_DOUBLE_EQ(d.offset(0).x(), 0.05);
  EXPECT_DOUBLE_EQ(d.offset(0).y(), -0.05);
  EXPECT_DOUBLE_EQ(d.rate(0).x(), 0.0);  // the applied rate, after the bound
}

TEST(FootDamping, LevelsASoleInTheAir) {
  FootDampingSettings s;
  s.levelGain = 10.0;
  FootDamping d(s);
  // A sole rolled +0.02 rad and pitched -0.01 rad: the ankle turns it back.
  d.updateFree(0, Vec2(0.02, -0.01), kDt);
  EXPECT_NEAR(d.rate(0).x(), -0.2, 1e-12);
  EXPECT_NEAR(d.rate(0).y(), 0.1, 1e-12);
  // Closing the loop on a sole whose tilt is (initial tilt + offset) drives the tilt to zero.
  const Vec2 initial(0.02, -0.01);
  for (int k = 0; k < 2000; ++k) d.updateFree(0, initial + d.offset(0), kDt);
  EXPECT_LT((initial + d.offset(0)).norm(), 1e-6);
  d.reset();
  EXPECT_EQ(d.offset(0), Vec2::Zero());
}

}  // namespace
}  // namespace wos::control
