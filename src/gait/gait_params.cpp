#include "wos/gait/gait_params.hpp"

#include <algorithm>
#include <cmath>

namespace wos::gait {

ZmpVelocityBound proposition2Bound(const GaitParams& p) {
  const double h = kGravity / (p.eta * p.eta);  // g / eta^2: CoM height over the ZMP at rest [m]
  const double dz = p.boxSize.z();
  const auto bound = [&](double d, double dBox) {
    if (!(d > dBox)) return -1.0;
    const double s = dz / (d - dBox);  // slope of segment AB in Fig. 11
    return p.eta * (h - d * s) / (1.0 + s);
  };
  ZmpVelocityBound b;
  b.vx = bound(p.footprint.length, p.boxSize.x());
  b.vy = bound(p.footprint.width, p.boxSize.y());
  b.vmax = std::min(b.vx, b.vy);
  return b;
}

double zmpVelocityLimit(const GaitParams& p) {
  return p.zmpVelocityLimit > 0.0 ? p.zmpVelocityLimit : proposition2Bound(p).vmax;
}

std::string GaitParams::validate() const {
  const auto finitePositive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finitePositive(eta)) return "eta must be positive";
  // eta^2 = g / h: the CoM between 1 mm and 1 km above the ZMP.
  if (eta < 0.099 || eta > 99.1) return "eta must lie in [0.099, 99.1] 1/s";
  if (!finitePositive(delta)) return "delta must be positive";
  if (horizon < 1) return "horizon C must be at least 1";
  if (!std::isfinite(beta) || beta < 0.0) return "beta must be non-negative";
  if (!finitePositive(boxSize.x()) || !finitePositive(boxSize.y()) || !finitePositive(boxSize.z()))
    return "moving-box sizes must be positive";
  if (!finitePositive(footprint.length) || !finitePositive(footprint.width))
    return "footprint sizes must be positive";
  if (boxSize.x() >= footprint.length || boxSize.y() >= footprint.width)
    return "the moving box must be smaller than the footprint";
  if (!std::isfinite(zmpVelocityLimit)) return "zmp velocity limit must be finite";
  if (!(wos::gait::zmpVelocityLimit(*this) > 0.0))
    return "Proposition 2 gives no positive ZMP velocity bound for this box and footprint";
  if (!std::isfinite(initialHold) || initialHold < 0.0) return "initial hold must be >= 0";
  if (!finitePositive(initialShift)) return "initial shift must be positive";
  if (!std::isfinite(settleDuration) || settleDuration < 0.0) return "settle duration must be >= 0";
  if (settleDuration > 600.0) return "settle duration must be at most 600 s";
  if (initialHold > 60.0 || initialShift > 60.0) return "initial hold and shift: at most 60 s";
  if (delta < 1e-4 || delta > 1.0) return "delta must lie in [1e-4, 1] s";
  if (horizon > 10000) return "horizon C must be at most 10000";
  if (planCapacity < 2) return "plan capacity must be at least 2";
  return {};
}

}  // namespace wos::gait
