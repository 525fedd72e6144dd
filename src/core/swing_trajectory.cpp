#include "wos/core/swing_trajectory.hpp"

#include <algorithm>

#include "wos/core/angles.hpp"

namespace wos {

TimeScaling quinticScaling(double tau) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  return {10 * t3 - 15 * t4 + 6 * t5, 30 * t2 - 60 * t3 + 30 * t4, 60 * tau - 180 * t2 + 120 * t3};
}

namespace {

// sigma(tau) and its derivatives w.r.t. tau.
TimeScaling progress(double tau) {
  constexpr double v = SwingTrajectory::kVerticalPhase;
  constexpr double k = 1.0 / (1.0 - 2.0 * v);
  const double u = (tau - v) * k;
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const TimeScaling q = quinticScaling(u);
  return {q.s, q.ds * k, q.dds * k * k};
}

// bump(tau) and its derivatives w.r.t. tau: s(2 tau) on the lift, 1 - s(2 tau - 1) after.
TimeScaling bumpScaling(double tau) {
  if (tau <= 0.5) {
    const TimeScaling q = quinticScaling(2.0 * tau);
    return {q.s, 2.0 * q.ds, 4.0 * q.dds};
  }
  const TimeScaling q = quinticScaling(2.0 * tau - 1.0);
  return {1.0 - q.s, -2.0 * q.ds, -4.0 * q.dds};
}

}  // namespace

double SwingTrajectory::horizontalProgress(double tau) {
  return progress(std::clamp(tau, 0.0, 1.0)).s;
}

double SwingTrajectory::bump(double tau) {
  return bumpScaling(std::clamp(tau, 0.0, 1.0)).s;
}

double SwingTrajectory::base(double tau, double za, double zb) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double top = std::max(za, zb);
  // Lift: za + (top - za) b; descent: zb + (top - zb) b, with b = bump(tau).
  return tau <= 0.5 ? za + (top - za) * bump(tau) : zb + (top - zb) * bump(tau);
}

SwingSample SwingTrajectory::atPhase(double tau) const {
  tau = std::clamp(tau, 0.0, 1.0);
  const TimeScaling p = progress(tau);
  const TimeScaling b = bumpScaling(tau);
  const double T = singleSupportDuration;
  const Vec3 delta = to.position - from.position;
  const double dtheta = angleDiff(to.theta, from.theta);
  const double za = from.position.z(), zb = to.position.z();
  const double top = std::max(za, zb) + apexHeight;
  // z = z_end + (top - z_end) bump, z_end = za on the lift, zb on the descent.
  const double zEnd = tau <= 0.5 ? za : zb;

  SwingSample out;
  out.position = from.position + p.s * delta;
  out.position.z() = zEnd + (top - zEnd) * b.s;
  out.theta = wrapAngle(from.theta + p.s * dtheta);
  out.velocity = (p.ds / T) * delta;
  out.velocity.z() = (top - zEnd) * b.ds / T;
  out.thetaRate = p.ds * dtheta / T;
  out.acceleration = (p.dds / (T * T)) * delta;
  out.acceleration.z() = (top - zEnd) * b.dds / (T * T);
  return out;
}

SwingSample SwingTrajectory::at(double t) const {
  if (t >= singleSupportDuration) return atPhase(1.0);
  return atPhase(t / singleSupportDuration);
}

}  // namespace wos
