#include "wos/pipeline/zmp_compensation.hpp"

#include <cmath>
#include <cstddef>

namespace wos::pipeline {

std::vector<Vec2> multibodyZmp(const std::vector<MotionSample>& motion, double delta, double mass,
                               double gravity) {
  const std::size_t n = motion.size();
  std::vector<Vec2> zmp(n, Vec2::Zero());
  if (n < 3) {
    for (std::size_t k = 0; k < n; ++k) zmp[k] = motion[k].com.head<2>();
    return zmp;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const MotionSample &a = motion[k - 1], &b = motion[k], &c = motion[k + 1];
    const Vec3 acc = (c.com - 2.0 * b.com + a.com) / (delta * delta);
    const Vec3 lDot = (c.angularMomentum - a.angularMomentum) / (2.0 * delta);
    const double fz = gravity + acc.z();  // vertical ground reaction per unit mass [m/s^2]
    const double h = b.com.z() - b.zmpReference.z();
    zmp[k].x() = b.com.x() - h * acc.x() / fz - lDot.y() / (mass * fz);
    zmp[k].y() = b.com.y() - h * acc.y() / fz + lDot.x() / (mass * fz);
  }
  zmp[0] = zmp[1];
  zmp[n - 1] = zmp[n - 2];
  return zmp;
}

std::vector<Vec2> zmpCancellingComShift(const std::vector<Vec2>& error, double delta, double eta) {
  const std::size_t n = error.size();
  std::vector<Vec2> forward(n, Vec2::Zero()), shift(n, Vec2::Zero());
  const double a = std::exp(-eta * delta);
  // Discrete kernel w a^|k - j| with w = (1 - a) / (1 + a): its sum over all j is 1, as the
  // continuous kernel's (eta / 2) exp(-eta |t - s|) integral, so a constant error is cancelled by
  // a constant shift exactly.
  const double w = (1.0 - a) / (1.0 + a);
  Vec2 acc = Vec2::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    acc = error[k] + a * acc;
    forward[k] = acc;
  }
  acc.setZero();
  for (std::size_t i = n; i-- > 0;) {
    acc = error[i] + a * acc;
    shift[i] = -w * (forward[i] + acc - error[i]);
  }
  return shift;
}

}  // namespace wos::pipeline
