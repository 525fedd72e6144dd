#pragma once
/// @file prediction_model.hpp
/// The prediction model of IS-MPC (paper Sec. 3.3.1-3.3.2): the 3D LIP-like dynamics Eq. (10),
///   p_c'' = eta^2 (p_c - p_z) - g,     g = (0, 0, g),
/// dynamically extended with the ZMP velocity p_z' as input, held constant over each control step
/// delta and integrated exactly; the divergent component p_u = p_c + p_c'/eta (Eq. 11); and the
/// stability constraint Eq. (14) for a ZMP trajectory that is piecewise linear between samples.

#include <Eigen/Core>

#include "wos/core/types.hpp"

namespace wos::gait {

/// State of the extended model: CoM position and velocity, ZMP position (world frame).
struct LipState {
  Vec3 com = Vec3::Zero();     ///< p_c [m]
  Vec3 comVel = Vec3::Zero();  ///< p_c' [m/s]
  Vec3 zmp = Vec3::Zero();     ///< p_z [m]
};

/// The gravity drift g/eta^2 along z: the CoM sits this high above the ZMP at rest [m].
Vec3 restOffset(double eta);

/// CoM acceleration of Eq. (10) [m/s^2].
Vec3 comAcceleration(const LipState& s, double eta);

/// Divergent component of motion p_u = p_c + p_c'/eta (Sec. 3.3.2) [m].
Vec3 divergentComponent(const LipState& s, double eta);

/// Exact solution of Eq. (10) after dt [s] with constant ZMP velocity u [m/s]: with
/// e = p_c - p_z - g/eta^2, e'' = eta^2 e, so e(t) = e0 cosh(eta t) + (e0'/eta) sinh(eta t).
LipState integrate(const LipState& s, const Vec3& u, double eta, double dt);

/// eta * integral over [a, b] of exp(-eta (tau - t0)) p(tau) dtau, for p linear from pa at tau = a
/// to pb at tau = b; b = +inf requires pa = pb (a constant tail) [m].
Vec3 discountedIntegral(double eta, double t0, double a, double b, const Vec3& pa, const Vec3& pb);

/// The stability constraint Eq. (14) over C steps of delta, for a ZMP that is linear between its
/// samples z_0 (now) .. z_C: eta int_{t_k}^{t_k + C delta} e^{-eta (tau - t_k)} p_z dtau
/// = sum_{i=0}^{C} w_i z_i. This is the one dense row per axis of the QP.
class StabilityConstraint {
 public:
  /// Computes the weights w_0..w_C.
  StabilityConstraint(double eta, double delta, int horizon);
  /// The weights w_0..w_C (C + 1 entries).
  const Eigen::VectorXd& weights() const { return w_; }
  /// Right-hand side of sum_{i=1}^{C} w_i z_i = p_u - c~ - g/eta^2 - w_0 z_0, Eqs. (14)-(15),
  /// for one axis: dcm = p_u^k, tail = c~^k, z0 = p_z^k, gravityOffset = g/eta^2 (z) or 0.
  double rhs(double dcm, double tail, double z0, double gravityOffset) const {
    return dcm - tail - gravityOffset - w_(0) * z0;
  }

 private:
  Eigen::VectorXd w_;
};

}  // namespace wos::gait
