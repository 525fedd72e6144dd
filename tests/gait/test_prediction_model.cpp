// The prediction model, the stability row and the anticipative tail against numerical integration
// of Eq. (10) and numerical quadrature.

#include <gtest/gtest.h>

#include <random>

#include "wos/core/angles.hpp"
#include "wos/gait/gait_params.hpp"
#include "wos/gait/moving_box.hpp"
#include "wos/gait/prediction_model.hpp"

using namespace wos;
using namespace wos::gait;

namespace {

// RK4 of Eq. (10) with the ZMP p_z(t) = z0 + u t, many small steps.
LipState rk4(const LipState& s0, const Vec3& u, double eta, double dt, int substeps) {
  const Vec3 g(0, 0, kGravity);
  const double h = dt / substeps;
  Vec3 c = s0.com, v = s0.comVel;
  for (int i = 0; i < substeps; ++i) {
    const double t = i * h;
    const auto acc = [&](const Vec3& cc, double tt) {
      return (eta * eta * (cc - (s0.zmp + tt * u)) - g).eval();
    };
    const Vec3 k1v = acc(c, t), k1c = v;
    const Vec3 k2v = acc(c + 0.5 * h * k1c, t + 0.5 * h), k2c = v + 0.5 * h * k1v;
    const Vec3 k3v = acc(c + 0.5 * h * k2c, t + 0.5 * h), k3c = v + 0.5 * h * k2v;
    const Vec3 k4v = acc(c + h * k3c, t + h), k4c = v + h * k3v;
    c += h / 6 * (k1c + 2 * k2c + 2 * k3c + k4c);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  LipState out;
  out.com = c;
  out.comVel = v;
  out.zmp = s0.zmp + dt * u;
  return out;
}

// eta int_{t0}^{t1} e^{-eta (tau - t0)} f(tau) dtau by composite Simpson.
template <class F>
Vec3 quadrature(double eta, double t0, double t1, F f, int n = 20000) {
  const double h = (t1 - t0) / n;
  Vec3 s = Vec3::Zero();
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    s += w * std::exp(-eta * (t - t0)) * f(t);
  }
  return eta * h / 3.0 * s;
}

}  // namespace

TEST(PredictionModel, ExactIntegrationMatchesRk4) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n01;
  const double eta = 3.6, delta = 0.01;
  LipState exact, num;
  exact.com = Vec3(0.1, -0.05, 0.8);
  exact.comVel = Vec3(0.2, 0.1, -0.05);
  exact.zmp = Vec3(0.0, 0.02, 0.03);
  num = exact;
  for (int k = 0; k < 100; ++k) {
    const Vec3 u(0.3 * n01(rng), 0.3 * n01(rng), 0.1 * n01(rng));
    exact = integrate(exact, u, eta, delta);
    num = rk4(num, u, eta, delta, 50);
  }
  EXPECT_LT((exact.com - num.com).norm(), 1e-9);
  EXPECT_LT((exact.comVel - num.comVel).norm(), 1e-8);
  EXPECT_LT((exact.zmp - num.zmp).norm(), 1e-12);
}

TEST(PredictionModel, StaticEquilibriumIsARestPoint) {
  LipState s;
  s.zmp = Vec3(1.0, 2.0, 0.3);
  s.com = s.zmp + restOffset(3.6);
  const LipState t = integrate(s, Vec3::Zero(), 3.6, 0.5);
  EXPECT_LT((t.com - s.com).norm(), 1e-12);
  EXPECT_LT(t.comVel.norm(), 1e-12);
  EXPECT_LT(comAcceleration(s, 3.6).norm(), 1e-12);
}

TEST(PredictionModel, DivergentComponentFollowsEq11) {
  // p_u' = eta (p_u - p_z) - g / eta, checked by central differences of the exact flow.
  const double eta = 3.6, h = 1e-5;
  LipState s;
  s.com = Vec3(0.05, 0.02, 0.78);
  s.comVel = Vec3(0.3, -0.1, 0.02);
  s.zmp = Vec3(0.01, 0.0, 0.0);
  const Vec3 u(0.2, -0.1, 0.05);
  const Vec3 dpu = (divergentComponent(integrate(s, u, eta, h), eta) -
                    divergentComponent(integrate(s, u, eta, -h), eta)) /
                   (2 * h);
  const Vec3 expected = eta * (divergentComponent(s, eta) - s.zmp) - Vec3(0, 0, kGravity / eta);
  EXPECT_LT((dpu - expected).norm(), 1e-6);
}

TEST(StabilityConstraint, WeightsMatchQuadratureOfPiecewiseLinearZmp) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n01;
  const double eta = 3.6, delta = 0.01;
  const int c = 100;
  const StabilityConstraint sc(eta, delta, c);
  std::vector<double> z(c + 1);
  for (double& v : z) v = n01(rng);
  double viaWeights = 0.0;
  for (int i = 0; i <= c; ++i) viaWeights += sc.weights()(i) * z[static_cast<std::size_t>(i)];
  const auto zmp = [&](double t) {
    const int i = std::min(c - 1, static_cast<int>(t / delta));
    const double a = t / delta - i;
    return Vec3((1 - a) * z[static_cast<std::size_t>(i)] + a * z[static_cast<std::size_t>(i + 1)],
                0, 0);
  };
  // Simpson per interval (exact kinks at the samples).
  double num = 0.0;
  for (int i = 0; i < c; ++i)
    num += std::exp(-eta * i * delta) * quadrature(eta, i * delta, (i + 1) * delta, zmp, 40).x();
  EXPECT_NEAR(viaWeights, num, 1e-10);
  // A constant ZMP gives 1 - e^{-eta C delta}.
  EXPECT_NEAR(sc.weights().sum(), 1.0 - std::exp(-eta * c * delta), 1e-13);
}

TEST(StabilityConstraint, SatisfiedConditionKeepsTheCoMBounded) {
  // If p_u = eta int_t^inf e^{-eta(tau-t)} p_z + g/eta^2 (Eq. 12) for a ZMP that moves and then
  // stops, integrating Eq. (10) with that ZMP ends at rest over the final ZMP.
  const double eta = 3.6, delta = 0.01;
  const int c = 100;
  const StabilityConstraint sc(eta, delta, c);
  std::vector<double> z(c + 1);
  for (int i = 0; i <= c; ++i) z[static_cast<std::size_t>(i)] = 0.2 * std::sin(0.05 * i);
  double integral = 0.0;
  for (int i = 0; i <= c; ++i) integral += sc.weights()(i) * z[static_cast<std::size_t>(i)];
  integral += std::exp(-eta * c * delta) * z.back();  // the ZMP stays at z_C for ever
  LipState s;
  s.zmp = Vec3(z[0], 0, 0);
  s.com = Vec3(0.05, 0, restOffset(eta).z());
  s.comVel = Vec3(eta * (integral - s.com.x()), 0, 0);  // p_u = integral (x axis)
  for (int i = 0; i < c; ++i)
    s = integrate(
        s,
        Vec3((z[static_cast<std::size_t>(i + 1)] - z[static_cast<std::size_t>(i)]) / delta, 0, 0),
        eta, delta);
  // 5 s more: the stable mode has died out (e^-18), while an error of 1e-9 in p_u would have grown
  // to e^18 1e-9 = 0.07 m in the unstable one.
  for (int i = 0; i < 500; ++i) s = integrate(s, Vec3::Zero(), eta, delta);
  EXPECT_NEAR(s.com.x(), z.back(), 1e-5);
  EXPECT_NEAR(s.comVel.x(), 0.0, 1e-4);
}

TEST(MovingBox, FollowsEq17And18) {
  MovingBox box;
  box.reset({Vec3(0, 0, 0), 0.0}, 0.0);
  box.holdUntil(0.6);
  box.slideTo({Vec3(0.2, 0.4, 0.1), 3.0}, 1.0);  // across the +-pi cut: anglin takes the short arc
  EXPECT_LT((box.at(0.3).center - Vec3(0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((box.at(0.8).center - Vec3(0.1, 0.2, 0.05)).norm(), 1e-12);
  EXPECT_NEAR(box.at(0.8).yaw, 1.5, 1e-12);
  EXPECT_LT((box.at(5.0).center - Vec3(0.2, 0.4, 0.1)).norm(), 1e-15);
  MovingBox wrap;
  wrap.reset({Vec3::Zero(), 3.0}, 0.0);
  wrap.slideTo({Vec3::Zero(), -3.0}, 1.0);
  EXPECT_NEAR(std::abs(wrap.at(0.5).yaw), kPi, 1e-9);  // through pi, not through 0
  // Truncation keeps the pose of the cut and rests there.
  box.truncate(0.8);
  EXPECT_LT((box.at(2.0).center - Vec3(0.1, 0.2, 0.05)).norm(), 1e-12);
  EXPECT_NEAR(box.endTime(), 0.8, 1e-15);
}

TEST(MovingBox, TailIntegralMatchesQuadrature) {
  MovingBox box;
  box.reset({Vec3(0, 0.1, 0), 0.0}, 0.0);
  box.holdUntil(0.6);
  box.slideTo({Vec3(0.2, -0.1, 0.12), 0.0}, 1.0);
  box.holdUntil(1.6);
  box.slideTo({Vec3(0.4, 0.0, 0.12), 0.0}, 2.0);
  const double eta = 3.6;
  for (double from : {0.0, 0.3, 0.85, 1.7, 2.5}) {
    const double tk = from - 1.0;
    const Vec3 tail = box.tailIntegral(from, tk, eta);
    // Quadrature to t = 14 s past `from`, plus the exact rest beyond.
    const double end = from + 14.0;
    const Vec3 num = std::exp(-eta * (from - tk)) *
                         quadrature(
                             eta, from, end, [&](double t) { return box.at(t).center; }, 200000) +
                     std::exp(-eta * (end - tk)) * box.endPose().center;
    EXPECT_LT((tail - num).norm(), 1e-9) << "from " << from;
  }
}

TEST(GaitParams, Proposition2BoundFromEq22) {
  GaitParams p;
  const ZmpVelocityBound b = proposition2Bound(p);
  // The bound makes Eq. (22) an equality in the limiting axis.
  const double h = kGravity / (p.eta * p.eta);
  const auto slackOf22 = [&](double d, double db, double v) {
    return (h - p.boxSize.z() / 2 - v / p.eta) / (d / 2 + db / 2 + v / p.eta) -
           (p.boxSize.z() / 2) / (d / 2 - db / 2);
  };
  EXPECT_NEAR(slackOf22(p.footprint.length, p.boxSize.x(), b.vx), 0.0, 1e-12);
  EXPECT_NEAR(slackOf22(p.footprint.width, p.boxSize.y(), b.vy), 0.0, 1e-12);
  EXPECT_GT(slackOf22(p.footprint.width, p.boxSize.y(), 0.9 * b.vy), 0.0);
  EXPECT_LT(slackOf22(p.footprint.width, p.boxSize.y(), 1.1 * b.vy), 0.0);
  EXPECT_DOUBLE_EQ(b.vmax, std::min(b.vx, b.vy));
  EXPECT_LT(b.vy, b.vx);              // the narrow side of the foot limits
  EXPECT_NEAR(b.vmax, 1.4968, 1e-3);  // HRP-4 footprint 0.25 x 0.13, d~ = 0.05, eta = 3.6
  EXPECT_TRUE(p.validate().empty());
  p.boxSize.y() = 0.2;
  EXPECT_FALSE(p.validate().empty());
}
