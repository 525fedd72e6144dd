#include "wos/gait/prediction_model.hpp"

#include <cmath>

namespace wos::gait {

Vec3 restOffset(double eta) {
  return Vec3(0.0, 0.0, kGravity / (eta * eta));
}

Vec3 comAcceleration(const LipState& s, double eta) {
  return eta * eta * (s.com - s.zmp) - Vec3(0.0, 0.0, kGravity);
}

Vec3 divergentComponent(const LipState& s, double eta) {
  return s.com + s.comVel / eta;
}

LipState integrate(const LipState& s, const Vec3& u, double eta, double dt) {
  const double ch = std::cosh(eta * dt), sh = std::sinh(eta * dt);
  const Vec3 e0 = s.com - s.zmp - restOffset(eta);
  const Vec3 de0 = s.comVel - u;
  LipState out;
  out.zmp = s.zmp + dt * u;
  const Vec3 e = ch * e0 + (sh / eta) * de0;
  const Vec3 de = (eta * sh) * e0 + ch * de0;
  out.com = e + out.zmp + restOffset(eta);
  out.comVel = de + u;
  return out;
}

Vec3 discountedIntegral(double eta, double t0, double a, double b, const Vec3& pa, const Vec3& pb) {
  const double ea = std::exp(-eta * (a - t0));
  if (std::isinf(b)) return ea * pa;
  const double len = b - a;
  if (!(len > 0.0)) return Vec3::Zero();
  const double x = eta * len, ex = std::exp(-x);
  // eta int_0^T e^{-eta s} ds = 1 - e^{-x};  eta int_0^T e^{-eta s} s/T ds = (1 - e^{-x}(1+x))/x.
  const double m0 = -std::expm1(-x);
  const double m1 = x > 1e-4 ? (1.0 - ex * (1.0 + x)) / x : x / 2.0 - x * x / 3.0;
  return ea * (m0 * pa + m1 * (pb - pa));
}

StabilityConstraint::StabilityConstraint(double eta, double delta, int horizon)
    : w_(Eigen::VectorXd::Zero(horizon + 1)) {
  // Over one step [t_i, t_i + delta]: eta int e^{-eta(tau - t_k)} p_z = e^{-eta i delta} (a z_i +
  // b z_{i+1}), with b = (1 - lam (1 + eta delta)) / (eta delta), a = 1 - lam - b, lam = e^{-eta
  // delta}.
  const double x = eta * delta, lam = std::exp(-x);
  const double b = (1.0 - lam * (1.0 + x)) / x;
  const double a = (1.0 - lam) - b;
  double decay = 1.0;  // e^{-eta i delta}
  for (int i = 0; i < horizon; ++i) {
    w_(i) += a * decay;
    w_(i + 1) += b * decay;
    decay *= lam;
  }
}

}  // namespace wos::gait
