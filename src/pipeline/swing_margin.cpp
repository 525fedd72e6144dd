#include "wos/pipeline/swing_margin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "wos/core/angles.hpp"
#include "wos/qp/banded_qp.hpp"
#include "wos/qp/dual_active_set.hpp"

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

// The travel of the toe from f^a to f^b: the centre's distance plus half the sole's length times
// the turn [m].
double toeTravel(const SwingTrajectory& step, const FootGeometry& foot) {
  return (step.to.xy() - step.from.xy()).norm() +
         0.5 * foot.length * std::abs(angleDiff(step.to.theta, step.from.theta));
}

}  // namespace

std::vector<double> requiredSoleHeights(const SwingTrajectory& step, const ElevationMap& map,
                                        const FootGeometry& foot, const SwingMarginOptions& o,
                                        int n) {
  const Vec2 a = step.from.xy(), dxy = step.to.xy() - a;
  const double dth = angleDiff(step.to.theta, step.from.theta);
  const double span = toeTravel(step, foot);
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
      if (z > floorZ + o.floorTolerance) top = std::max(top, static_cast<double>(z));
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

namespace {

// The knot values of the Hermite interpolant at knot k: z, dz/dtau, d2z/dtau2 (central
// differences; one-sided at the ends).
struct Knot {
  double z, d, dd;
};

Knot knotAt(const std::vector<double>& z, std::size_t k) {
  const std::size_t n = z.size() - 1;
  const double h = 1.0 / static_cast<double>(n);
  if (k == 0) return {z[0], (z[1] - z[0]) / h, 0.0};
  if (k == n) return {z[n], (z[n] - z[n - 1]) / h, 0.0};
  return {z[k], (z[k + 1] - z[k - 1]) / (2 * h), (z[k + 1] - 2 * z[k] + z[k - 1]) / (h * h)};
}

// Quintic Hermite interpolation between two knots on an interval of length h, at u in [0, 1]:
// derivative order 0, 1 or 2 with respect to tau.
double hermite(const Knot& a, const Knot& b, double h, double u, int order) {
  // Basis of p(u) = sum of a.z H0 + a.d h H1 + a.dd h^2 H2 + b.z H3 + b.d h H4 + b.dd h^2 H5.
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  double H[6];
  if (order == 0) {
    H[0] = 1 - 10 * u3 + 15 * u4 - 6 * u5;
    H[1] = u - 6 * u3 + 8 * u4 - 3 * u5;
    H[2] = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5);
    H[3] = 10 * u3 - 15 * u4 + 6 * u5;
    H[4] = -4 * u3 + 7 * u4 - 3 * u5;
    H[5] = 0.5 * (u3 - 2 * u4 + u5);
  } else if (order == 1) {
    H[0] = -30 * u2 + 60 * u3 - 30 * u4;
    H[1] = 1 - 18 * u2 + 32 * u3 - 15 * u4;
    H[2] = 0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4);
    H[3] = 30 * u2 - 60 * u3 + 30 * u4;
    H[4] = -12 * u2 + 28 * u3 - 15 * u4;
    H[5] = 0.5 * (3 * u2 - 8 * u3 + 5 * u4);
  } else {
    H[0] = -60 * u + 180 * u2 - 120 * u3;
    H[1] = -36 * u + 96 * u2 - 60 * u3;
    H[2] = 0.5 * (2 - 18 * u + 36 * u2 - 20 * u3);
    H[3] = 60 * u - 180 * u2 + 120 * u3;
    H[4] = -24 * u + 84 * u2 - 60 * u3;
    H[5] = 0.5 * (6 * u - 24 * u2 + 20 * u3);
  }
  const double p = a.z * H[0] + a.d * h * H[1] + a.dd * h * h * H[2] + b.z * H[3] + b.d * h * H[4] +
                   b.dd * h * h * H[5];
  return order == 0 ? p : order == 1 ? p / h : p / (h * h);
}

double evaluate(const std::vector<double>& z, double tau, int order) {
  if (z.size() < 2) return 0.0;
  const std::size_t n = z.size() - 1;
  const double u = std::clamp(tau, 0.0, 1.0) * static_cast<double>(n);
  const std::size_t k = std::min(static_cast<std::size_t>(u), n - 1);
  const double h = 1.0 / static_cast<double>(n);
  return hermite(knotAt(z, k), knotAt(z, k + 1), h, u - static_cast<double>(k), order);
}

}  // namespace

double SwingHeightProfile::height(double tau) const {
  return evaluate(z, tau, 0);
}

double SwingHeightProfile::rate(double tau) const {
  return evaluate(z, tau, 1);
}

double SwingHeightProfile::curvature(double tau) const {
  return evaluate(z, tau, 2);
}

SwingHeightProfile smoothClearanceProfile(const SwingTrajectory& step, const ElevationMap& map,
                                          const FootGeometry& foot, const SwingMarginOptions& o,
                                          const SwingProfileLimits& lim) {
  SwingHeightProfile out;
  const int n = std::max(20, lim.samples);
  const double za = step.from.position.z(), zb = step.to.position.z();
  const double T = step.singleSupportDuration;
  const double h = T / n;  // time between samples [s]
  const std::vector<double> need = requiredSoleHeights(step, map, foot, o, n);
  // Lower bounds: the map's requirement, and a lift of h_min above the footstep being left
  // (first half) or reached (second half) while the foot moves horizontally, up to the
  // touch-down phase before the final vertical descent (the vertical phases only keep the sole
  // above its footstep).
  // Towards the landing the lift tapers to 0 over the last lim.landingLiftRamp of the toe's
  // travel (the sole still clears the map by `need`, and it stays above the landing's height).
  const double tv = SwingTrajectory::kVerticalPhase;
  const double travel = toeTravel(step, foot);
  std::vector<double> lower(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double tau = static_cast<double>(k) / n;
    double nk = need[static_cast<std::size_t>(k)];
    // Unknown cells under the sweep (an on-line map): at least as high as the step's own swing
    // there, which the planner checked, rather than that swing's shape for the whole step.
    if (std::isinf(nk) && nk > 0) nk = step.atPhase(tau).position.z();
    const bool moving = tau >= tv - 1e-9 && tau <= 1.0 - tv + 1e-9;
    // While the sole only rises off or descends onto its footstep it cannot strike what its own
    // footprint touches (the top of a higher riser beside it, which R1 lets the sole touch): with
    // verticalPhasesFree only the swing's horizontal travel has obstacles.
    if (!moving && o.verticalPhasesFree) nk = -std::numeric_limits<double>::infinity();
    double minLift = moving ? o.hMin : 0.0;
    if (moving && tau > 0.5 && lim.landingLiftRamp > 0.0) {
      const double left = (1.0 - SwingTrajectory::horizontalProgress(tau)) * travel;
      minLift *= std::min(1.0, left / lim.landingLiftRamp);
    }
    const double lift = (tau <= 0.5 ? za : zb) + minLift;
    lower[static_cast<std::size_t>(k)] = std::max(lift, nk);
  }
  // Variables z_0..z_n; equalities: rest at lift-off (z_0 = z_1 = z_2 = z_a), touch-down at the
  // constant descent speed v_td (z_n = z_b, z_{n-1} = z_b + v_td h, z_{n-2} = z_b + 2 v_td h).
  const int nv = n + 1;
  qp::QpDims dims;
  dims.n = nv;
  dims.bandwidth = 3;
  dims.nEq = 6;
  // Rows: lower bounds (n - 5 interior samples), velocity (n), acceleration (n - 1), jerk (n - 2).
  const int nLower = n - 5, nVel = n, nAcc = n - 1, nJerk = n - 2;
  dims.nIneq = nLower + nVel + nAcc + nJerk;
  dims.maxRowNnz = 4;
  qp::BandedQp q(dims);
  // Objective: sum of squared third differences plus eps |z - lower|^2 (positive definite).
  constexpr double kEps = 1e-6;
  for (int k = 0; k + 3 <= n; ++k) {
    const double c[4] = {-1.0, 3.0, -3.0, 1.0};
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b <= a; ++b) {
        const int i = k + a, j = k + b;
        q.setHessian(i, j, q.hessian(i, j) + c[a] * c[b]);
      }
    }
  }
  for (int k = 0; k < nv; ++k) {
    q.setHessian(k, k, q.hessian(k, k) + kEps);
    q.gradient()(k) = -kEps * lower[static_cast<std::size_t>(k)];
  }
  q.eqMatrix().setZero();
  const double vtd = lim.touchdownSpeed;
  const int eqCol[6] = {0, 1, 2, n, n - 1, n - 2};
  const double eqVal[6] = {za, za, za, zb, zb + vtd * h, zb + 2 * vtd * h};
  for (int e = 0; e < 6; ++e) {
    q.eqMatrix()(e, eqCol[e]) = 1.0;
    q.eqRhs()(e) = eqVal[e];
    q.setEqSupport(e, eqCol[e], eqCol[e] + 1);
  }
  int r = 0;
  for (int k = 3; k <= n - 3; ++k)
    q.setRow(r++, k, 1.0, lower[static_cast<std::size_t>(k)], qp::kInf);
  const int tdStart = static_cast<int>(std::floor((1.0 - lim.touchdownPhase) * n));
  for (int k = 0; k < n; ++k) {
    const double v = lim.maxSpeed * h;
    const double lo = k >= tdStart ? -std::min(lim.maxSpeed, vtd) * h - 1e-12 : -v;
    q.setRow(r++, k, -1.0, k + 1, 1.0, lo, v);
  }
  const double a = lim.maxAcceleration * h * h;
  for (int k = 1; k < n; ++k) {
    const int cols[3] = {k - 1, k, k + 1};
    const double vals[3] = {1.0, -2.0, 1.0};
    q.setRow(r++, cols, vals, -a, a);
  }
  const double jmax = lim.maxJerk * h * h * h;
  for (int k = 0; k + 3 <= n; ++k) {
    const int cols[4] = {k, k + 1, k + 2, k + 3};
    const double vals[4] = {-1.0, 3.0, -3.0, 1.0};
    q.setRow(r++, cols, vals, -jmax, jmax);
  }
  qp::DualActiveSetSolver solver(dims);
  qp::QpSolution sol(dims);
  const qp::QpStatus st = solver.solve(q, sol);
  if (st != qp::QpStatus::Optimal) return out;
  out.z.assign(sol.x.data(), sol.x.data() + nv);
  return out;
}

double retimedClearanceProfile(const SwingTrajectory& step, const ElevationMap& map,
                               const FootGeometry& foot, const SwingMarginOptions& options,
                               const SwingProfileLimits& limits, double maxDuration,
                               SwingHeightProfile& profile) {
  SwingTrajectory s = step;
  while (true) {
    profile = smoothClearanceProfile(s, map, foot, options, limits);
    if (!profile.z.empty()) return s.singleSupportDuration;
    const double next = 1.1 * s.singleSupportDuration;
    if (next > maxDuration + 1e-9) break;
    s.singleSupportDuration = next;
  }
  profile = {};
  return step.singleSupportDuration;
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
