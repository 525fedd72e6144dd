#include "wos/core/swing_trajectory.hpp"

#include <algorithm>

#include "wos/core/angles.hpp"

namespace wos {

TimeScaling quinticScaling(double tau) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  return {10 * t3 - 15 * t4 + 6 * t5, 30 * t2 - 60 * t3 + 30 * t4, 60 * tau - 180 * t2 + 120 * t3};
}

SwingSample SwingTrajectory::atPhase(double tau) const {
  tau = std::clamp(tau, 0.0, 1.0);
  const TimeScaling q = quinticScaling(tau);
  const double T = singleSupportDuration;
  const Vec3 delta = to.position - from.position;
  const double dtheta = angleDiff(to.theta, from.theta);
  // Bump b(tau) = 64 tau^3 (1 - tau)^3 and its derivatives w.r.t. tau.
  const double u = 1.0 - tau;
  const double b = 64.0 * tau * tau * tau * u * u * u;
  const double db = 64.0 * (3 * tau * tau * u * u * u - 3 * tau * tau * tau * u * u);
  const double ddb =
      64.0 * (6 * tau * u * u * u - 18 * tau * tau * u * u + 6 * tau * tau * tau * u);

  SwingSample out;
  out.position = from.position + q.s * delta;
  out.position.z() += apexHeight * b;
  out.theta = wrapAngle(from.theta + q.s * dtheta);
  out.velocity = (q.ds / T) * delta;
  out.velocity.z() += apexHeight * db / T;
  out.thetaRate = q.ds * dtheta / T;
  out.acceleration = (q.dds / (T * T)) * delta;
  out.acceleration.z() += apexHeight * ddb / (T * T);
  return out;
}

SwingSample SwingTrajectory::at(double t) const {
  if (t >= singleSupportDuration) return atPhase(1.0);
  return atPhase(t / singleSupportDuration);
}

}  // namespace wos
