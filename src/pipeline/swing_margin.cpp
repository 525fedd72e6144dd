#include "wos/pipeline/swing_margin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "wos/core/angles.hpp"

namespace wos::pipeline {

namespace {

// Number of phase samples that keep the sole's travel between two of them below the spacing.
int sampleCount(const SwingTrajectory& step, const FootGeometry& foot,
                const SwingMarginOptions& o) {
  const double dth = angleDiff(step.to.theta, step.from.theta);
  const double length = foot.length + 2 * o.horizontalMargin;
  const double width = foot.width + 2 * o.horizontalMargin;
  const double travel =
      (step.to.xy() - step.from.xy()).norm() + 0.5 * std::hypot(length, width) * std::abs(dth);
  return std::max(
      8, static_cast<int>(std::ceil(SwingTrajectory::kMaxProgressRate * travel / o.sampleSpacing)));
}

}  // namespace

std::vector<double> requiredSoleHeights(const SwingTrajectory& step, const ElevationMap& map,
                                        const FootGeometry& foot, const SwingMarginOptions& o,
                                        int n) {
  const Vec2 a = step.from.xy(), dxy = step.to.xy() - a;
  const double dth = angleDiff(step.to.theta, step.from.theta);
  const double span = dxy.norm() + 0.5 * foot.length * std::abs(dth);  // travel of the toe [m]
  // Each sample's rectangle is grown by half the spacing so that together they cover the sweep.
  const double grow = 0.5 * o.sampleSpacing;
  std::vector<double> need(static_cast<std::size_t>(n) + 1,
                           -std::numeric_limits<double>::infinity());
  for (int k = 0; k <= n; ++k) {
    const double tau = static_cast<double>(k) / n;
    const double p = SwingTrajectory::horizontalProgress(tau);
    // The horizontal margin grows with the distance from the lift-off and touch-down poses (at
    // which the sole stands on its footstep, clear by R1); likewise the growth covering the
    // sweep between samples (none while the foot only rises or descends).
    const double m = std::min({o.horizontalMargin, p * span, (1.0 - p) * span});
    const double g = std::min({grow, p * span, (1.0 - p) * span});
    const OrientedRect r{a + p * dxy, wrapAngle(step.from.theta + p * dth),
                         foot.length + 2 * (m + g), foot.width + 2 * (m + g)};
    // Cells at or below the footstep being left (lift) or reached (descent) are not obstacles.
    const double floorZ = tau <= 0.5 ? step.from.position.z() : step.to.position.z();
    double top = -std::numeric_limits<double>::infinity();
    map.forEachCellIn(r, [&](const CellIndex& c) {
      const float z = map.at(c);
      if (std::isnan(z)) {
        top = std::numeric_limits<double>::infinity();
        return false;
      }
      if (z > floorZ + 1e-6) top = std::max(top, static_cast<double>(z));
      return true;
    });
    need[static_cast<std::size_t>(k)] = top + o.verticalMargin;
  }
  return need;
}

double safeApex(const SwingTrajectory& step, const ElevationMap& map, const FootGeometry& foot,
                const SwingMarginOptions& o) {
  const double za = step.from.position.z(), zb = step.to.position.z();
  const int n = sampleCount(step, foot, o);
  const std::vector<double> need = requiredSoleHeights(step, map, foot, o, n);
  double hReq = o.hMin;
  for (int k = 0; k <= n; ++k) {
    const double tau = static_cast<double>(k) / n;
    const double z = need[static_cast<std::size_t>(k)];
    if (std::isinf(z)) {
      if (z > 0) return -1.0;  // unknown cells
      continue;                // nothing above the floor here
    }
    const double base = SwingTrajectory::base(tau, za, zb);
    const double bump = SwingTrajectory::bump(tau);
    if (base >= z) continue;
    if (bump <= 1e-9) return -1.0;
    hReq = std::max(hReq, (z - base) / bump);
  }
  const int i = hReq <= o.hMin ? 0 : static_cast<int>(std::ceil((hReq - o.hMin) / o.dh - 1e-9));
  const double h = o.hMin + i * o.dh;
  return h <= o.hMax + 1e-12 ? h : -1.0;
}

double SwingHeightProfile::height(double tau) const {
  if (z.empty()) return 0.0;
  const double u = std::clamp(tau, 0.0, 1.0) * static_cast<double>(z.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(u), z.size() - 2);
  const double w = u - static_cast<double>(k);
  return (1.0 - w) * z[k] + w * z[k + 1];
}

double SwingHeightProfile::rate(double tau) const {
  if (z.empty()) return 0.0;
  const double n = static_cast<double>(z.size() - 1);
  const double u = std::clamp(tau, 0.0, 1.0) * n;
  const auto k = std::min(static_cast<std::size_t>(u), z.size() - 2);
  return (z[k + 1] - z[k]) * n;
}

SwingHeightProfile clearanceProfile(const SwingTrajectory& step, const ElevationMap& map,
                                    const FootGeometry& foot, const SwingMarginOptions& o,
                                    double verticalAcceleration) {
  SwingHeightProfile out;
  const double za = step.from.position.z(), zb = step.to.position.z();
  const int n = std::max(200, sampleCount(step, foot, o));
  const std::vector<double> need = requiredSoleHeights(step, map, foot, o, n);
  // z = need_k - (a_v / 2) (T_ss (tau - tau_k))^2: the lowest heights over every requirement
  // reachable with vertical acceleration a_v, i.e. A = a_v T_ss^2 / 2 per unit phase squared.
  const double T = step.singleSupportDuration;
  const double A = 0.5 * verticalAcceleration * T * T;
  std::vector<double> z(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) {
    const double tau = static_cast<double>(j) / n;
    double zj = SwingTrajectory::base(tau, za, zb) + o.hMin * SwingTrajectory::bump(tau);
    for (int k = 0; k <= n; ++k) {
      const double nk = need[static_cast<std::size_t>(k)];
      if (std::isinf(nk)) {
        if (nk > 0) return out;  // unknown cells: no profile
        continue;
      }
      const double d = tau - static_cast<double>(k) / n;
      zj = std::max(zj, nk - A * d * d);
    }
    z[static_cast<std::size_t>(j)] = zj;
  }
  // The foot must stand on its footsteps at lift-off and touch-down.
  if (z.front() > za + 1e-4 || z.back() > zb + 1e-4) return out;
  out.z = std::move(z);
  return out;
}

FootstepPlan withSafeApexes(const FootstepPlan& plan, const ElevationMap& map,
                            const FootGeometry& foot, const SwingMarginOptions& options) {
  FootstepPlan out = plan;
  // Margins relaxed in turn where the full ones admit no apex: a footstep next to a higher
  // riser (R1 allows the sole to touch it) cannot be approached with the sole enlarged.
  SwingMarginOptions noHorizontal = options;
  noHorizontal.horizontalMargin = 0.0;
  SwingMarginOptions none = noHorizontal;
  none.verticalMargin = 0.0;
  for (SwingTrajectory& s : out.steps) {
    for (const SwingMarginOptions* o :
         {&options, static_cast<const SwingMarginOptions*>(&noHorizontal),
          static_cast<const SwingMarginOptions*>(&none)}) {
      const double h = safeApex(s, map, foot, *o);
      if (h >= 0.0) {
        s.apexHeight = h;
        break;
      }
    }
  }
  return out;
}

}  // namespace wos::pipeline
