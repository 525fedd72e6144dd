#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wos/pipeline/zmp_compensation.hpp"

namespace wos::pipeline {
namespace {

constexpr double kDelta = 0.01;  // [s]
constexpr double kEta = 3.6;     // [1/s]

// The point-mass ZMP of a CoM sequence, dc - dc_ddot / eta^2, by central differences.
Vec2 pointMassZmp(const std::vector<Vec2>& c, std::size_t k) {
  return c[k] - (c[k + 1] - 2.0 * c[k] + c[k - 1]) / (kDelta * kDelta * kEta * kEta);
}

TEST(ZmpCompensation, ShiftCancelsASinusoidalError) {
  // A swing-like error: 8 cm at 2 Hz, for 6 s; away from the ends the shift's point-mass ZMP
  // must be -e (to the discretisation), and the shift itself much smaller than e (high
  // frequency: |dc| = |e| / (1 + omega^2 / eta^2)).
  const double omega = 2.0 * M_PI * 2.0;
  std::vector<Vec2> e(600);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double t = static_cast<double>(k) * kDelta;
    e[k] = Vec2(0.08 * std::sin(omega * t), -0.05 * std::cos(omega * t));
  }
  const std::vector<Vec2> dc = zmpCancellingComShift(e, kDelta, kEta);
  ASSERT_EQ(dc.size(), e.size());
  double peak = 0.0;
  for (std::size_t k = 150; k < 450; ++k) {
    EXPECT_NEAR((pointMassZmp(dc, k) + e[k]).norm(), 0.0, 0.004) << k;
    peak = std::max(peak, dc[k].norm());
  }
  const double expected = 0.08 / (1.0 + omega * omega / (kEta * kEta));
  EXPECT_NEAR(peak, expected, 0.2 * expected);
}

TEST(ZmpCompensation, ShiftOfAConstantErrorIsItsOpposite) {
  std::vector<Vec2> e(800, Vec2(0.03, -0.02));
  const std::vector<Vec2> dc = zmpCancellingComShift(e, kDelta, kEta);
  // Far from the ends (1 / eta = 0.28 s) the bounded solution is dc = -e.
  EXPECT_NEAR((dc[400] + e[400]).norm(), 0.0, 1e-6);
  // At the ends (zero error beyond) only half of it.
  EXPECT_NEAR(dc.front().x(), -0.5 * 0.03, 0.003);
}

TEST(ZmpCompensation, MultibodyZmpOfAPointMassIsTheLipZmp) {
  // No angular momentum, CoM at constant height h = g / eta^2 over the ground: the multi-body
  // ZMP is the LIP's p_c - p_c_ddot / eta^2.
  const double g = 9.81, h = g / (kEta * kEta);
  std::vector<MotionSample> m(300);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const double t = static_cast<double>(k) * kDelta;
    m[k].com = Vec3(0.1 * std::sin(3.0 * t), 0.05 * t * t, h);
    m[k].zmpReference = Vec3::Zero();
  }
  const std::vector<Vec2> z = multibodyZmp(m, kDelta, 38.0, g);
  for (std::size_t k = 1; k + 1 < m.size(); k += 37) {
    const double t = static_cast<double>(k) * kDelta;
    const Vec2 lip(0.1 * std::sin(3.0 * t) * (1.0 + 9.0 / (kEta * kEta)),
                   0.05 * t * t - 0.1 / (kEta * kEta));
    EXPECT_NEAR((z[k] - lip).norm(), 0.0, 1e-4) << k;
  }
}

TEST(ZmpCompensation, AngularMomentumRateMovesTheZmp) {
  // A constant L_y_dot = 10 N m on a 40 kg robot at rest: the ground reaction acts
  // L_y_dot / (m g) behind the CoM (Newton-Euler about the CoM).
  const double g = 9.81, mass = 40.0;
  std::vector<MotionSample> m(50);
  for (std::size_t k = 0; k < m.size(); ++k) {
    m[k].com = Vec3(0.2, 0.1, 0.75);
    m[k].angularMomentum = Vec3(0.0, 10.0 * static_cast<double>(k) * kDelta, 0.0);
  }
  const std::vector<Vec2> z = multibodyZmp(m, kDelta, mass, g);
  EXPECT_NEAR(z[20].x(), 0.2 - 10.0 / (mass * g), 1e-9);
  EXPECT_NEAR(z[20].y(), 0.1, 1e-9);
}

}  // namespace
}  // namespace wos::pipeline
