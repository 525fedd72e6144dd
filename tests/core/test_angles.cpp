#include <gtest/gtest.h>

#include "wos/core/angles.hpp"

using namespace wos;

TEST(Angles, WrapIsInHalfOpenInterval) {
  for (double a = -20.0; a < 20.0; a += 0.137) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
  }
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
}

TEST(Angles, AnglinTakesTheShorterArc) {
  EXPECT_NEAR(anglin(3.0, -3.0, 0.5), kPi, 1e-12);
  EXPECT_NEAR(anglin(0.2, 0.6, 0.25), 0.3, 1e-12);
  EXPECT_NEAR(meanAngle(-0.4, 0.4), 0.0, 1e-12);
  EXPECT_NEAR(angleDiff(-3.0, 3.0), 2 * kPi - 6.0, 1e-12);
}
