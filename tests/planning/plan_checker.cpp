#include "plan_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"
#include "wos/terrain/clearance_map.hpp"

namespace wos::planning::ptest {
namespace {

float heightOf(const ElevationMap& map, const CellIndex& c) {
  if (c.ix < 0 || c.iy < 0 || c.ix >= map.cellsX() || c.iy >= map.cellsY())
    return std::numeric_limits<float>::quiet_NaN();
  return map.elevationLayer()(c.ix, c.iy);
}

// Projection interval of a polygon on an axis.
void project(const std::vector<Vec2>& poly, const Vec2& axis, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const Vec2& p : poly) {
    const double d = p.dot(axis);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
}

bool overlapsWithArea(const std::vector<Vec2>& a, const std::vector<Vec2>& b,
                      const std::vector<Vec2>& axes) {
  for (const Vec2& ax : axes) {
    double alo, ahi, blo, bhi;
    project(a, ax, alo, ahi);
    project(b, ax, blo, bhi);
    if (std::min(ahi, bhi) - std::max(alo, blo) <= 1e-9) return false;
  }
  return true;
}

std::string at(std::size_t j) {
  return "f^" + std::to_string(j + 1) + ": ";
}

}  // namespace

std::vector<CellIndex> cellsUnderRect(const ElevationMap& map, const OrientedRect& r) {
  const Vec2 u(std::cos(r.yaw), std::sin(r.yaw)), v(-u.y(), u.x());
  const Vec2 a = 0.5 * r.length * u, b = 0.5 * r.width * v;
  const std::vector<Vec2> rect = {r.center - a - b, r.center + a - b, r.center + a + b,
                                  r.center - a + b};
  const double reach = 0.5 * std::hypot(r.length, r.width) + map.resolution();
  const CellIndex lo = map.index(r.center - Vec2(reach, reach));
  const CellIndex hi = map.index(r.center + Vec2(reach, reach));
  const std::vector<Vec2> axes = {Vec2(1, 0), Vec2(0, 1), u, v};
  std::vector<CellIndex> out;
  const double s = map.resolution();
  for (int ix = lo.ix; ix <= hi.ix; ++ix)
    for (int iy = lo.iy; iy <= hi.iy; ++iy) {
      const Vec2 o = map.origin() + s * Vec2(ix, iy);
      const std::vector<Vec2> sq = {o, o + Vec2(s, 0), o + Vec2(s, s), o + Vec2(0, s)};
      if (overlapsWithArea(rect, sq, axes)) out.push_back({ix, iy});
    }
  return out;
}

std::vector<CellIndex> cellsUnderDisc(const ElevationMap& map, const Vec2& c, double radius) {
  const double s = map.resolution();
  const CellIndex lo = map.index(c - Vec2(radius + s, radius + s));
  const CellIndex hi = map.index(c + Vec2(radius + s, radius + s));
  std::vector<CellIndex> out;
  for (int ix = lo.ix; ix <= hi.ix; ++ix)
    for (int iy = lo.iy; iy <= hi.iy; ++iy) {
      const Vec2 o = map.origin() + s * Vec2(ix, iy);
      const Vec2 q(std::clamp(c.x(), o.x(), o.x() + s), std::clamp(c.y(), o.y(), o.y() + s));
      if ((q - c).norm() < radius - 1e-9) out.push_back({ix, iy});
    }
  return out;
}

std::vector<std::string> checkPlan(const ElevationMap& map, const PlannerParameters& p,
                                   const FootGeometry& foot, const FootstepPlan& plan) {
  std::vector<std::string> bad;
  const std::string v = plan.validate();
  if (!v.empty()) bad.push_back("plan structure: " + v);
  if (!bad.empty()) return bad;
  const double m = p.footprintMargin;
  const auto sole = [&](const Vec2& xy, double yaw) {
    return OrientedRect{xy, yaw, foot.length + 2 * m, foot.width + 2 * m};
  };
  const auto& f = plan.footsteps;
  for (std::size_t j = 0; j < f.size(); ++j) {
    // R1: every cell under the (enlarged) sole is ground at the footstep's height.
    for (const CellIndex& c : cellsUnderRect(map, sole(f[j].xy(), f[j].theta))) {
      const float z = heightOf(map, c);
      if (!std::isfinite(z) || std::abs(z - f[j].position.z()) > p.heightTolerance) {
        bad.push_back(at(j) + "R1: cell (" + std::to_string(c.ix) + "," + std::to_string(c.iy) +
                      ") at height " + std::to_string(z) + " under the footprint at z " +
                      std::to_string(f[j].position.z()));
        break;
      }
    }
    if (j < 2) continue;
    // R2, Eqs. (1)-(3), from f^(j-1).
    const Footstep& a = f[j - 1];
    const Footstep& b = f[j];
    const Vec2 d = b.xy() - a.xy();
    const double lx = std::cos(a.theta) * d.x() + std::sin(a.theta) * d.y();
    double ly = -std::sin(a.theta) * d.x() + std::cos(a.theta) * d.y();
    ly += (b.foot == Foot::Right) ? p.kinematics.ell : -p.kinematics.ell;
    const double dz = b.position.z() - a.position.z();
    const double dth = std::remainder(b.theta - a.theta, 2 * kPi);
    const double e = 1e-7;
    if (lx < -p.kinematics.dxMinus - e || lx > p.kinematics.dxPlus + e ||
        ly < -p.kinematics.dyMinus - e || ly > p.kinematics.dyPlus + e)
      bad.push_back(at(j) + "R2: Eq. (1) violated");
    if (dz < -p.kinematics.dzMinus - e || dz > p.kinematics.dzPlus + e)
      bad.push_back(at(j) + "R2: Eq. (2) violated");
    if (dth < -p.kinematics.dthetaMinus - e || dth > p.kinematics.dthetaPlus + e)
      bad.push_back(at(j) + "R2: Eq. (3) violated");
    // R3 (ii): body cylinder B over the stance (f^(j-1), f^j).
    const Vec2 mid = 0.5 * (a.xy() + b.xy());
    const double top = 0.5 * (a.position.z() + b.position.z()) + p.body.zB;
    for (const CellIndex& c : cellsUnderDisc(map, mid, p.body.rB))
      if (!(heightOf(map, c) < top)) {
        bad.push_back(at(j) + "R3: body cylinder hits cell (" + std::to_string(c.ix) + "," +
                      std::to_string(c.iy) + ")");
        break;
      }
    // The support body disc (r_s) about the landing f^j.
    if (p.body.rS > 0)
      for (const CellIndex& c : cellsUnderDisc(map, b.xy(), p.body.rS))
        if (!(heightOf(map, c) < b.position.z() + p.body.zS)) {
          bad.push_back(at(j) + "R3: support body disc hits cell (" + std::to_string(c.ix) + "," +
                        std::to_string(c.iy) + ")");
          break;
        }
  }
  // R3 (i): the sole clears every cell along each swing trajectory, sampled at 1/4 cell.
  for (std::size_t j = 0; j < plan.steps.size(); ++j) {
    const SwingTrajectory& s = plan.steps[j];
    if (s.apexHeight < p.swing.hMin - 1e-9 || s.apexHeight > p.swing.hMax + 1e-9)
      bad.push_back("step " + std::to_string(j + 1) + ": apex outside [h_min, h_max]");
    const double travel = (s.to.xy() - s.from.xy()).norm() +
                          0.5 * std::hypot(foot.length + 2 * m, foot.width + 2 * m) *
                              std::abs(std::remainder(s.to.theta - s.from.theta, 2 * kPi));
    const int n = std::max(8, static_cast<int>(std::ceil(4 * SwingTrajectory::kMaxProgressRate *
                                                         travel / map.resolution())));
    bool ok = true;
    for (int k = 0; k <= n && ok; ++k) {
      const SwingSample q = s.atPhase(static_cast<double>(k) / n);
      for (const CellIndex& c : cellsUnderRect(map, sole(q.position.head<2>(), q.theta))) {
        const float z = heightOf(map, c);
        if (std::isnan(z) || z > q.position.z() + 2e-6) {
          bad.push_back("step " + std::to_string(j + 1) + ": swing sole hits cell (" +
                        std::to_string(c.ix) + "," + std::to_string(c.iy) + ") at tau " +
                        std::to_string(static_cast<double>(k) / n));
          ok = false;
          break;
        }
      }
    }
  }
  return bad;
}

double planCost(const ElevationMap& map, const PlannerParameters& p, const FootstepPlan& plan) {
  return planCost(map, p, FootGeometry{}, plan);
}

double planCost(const ElevationMap& map, const PlannerParameters& p, const FootGeometry& foot,
                const FootstepPlan& plan) {
  const Eigen::MatrixXf sigma =
      computeClearance(map, std::max(p.kinematics.dzMinus, p.kinematics.dzPlus));
  double c = 0;
  for (std::size_t j = 0; j + 2 < plan.footsteps.size(); ++j) {
    const Footstep& a = plan.footsteps[j];
    const Footstep& b = plan.footsteps[j + 2];
    c += p.weights.steps;
    c += p.weights.height * std::abs(b.position.z() - a.position.z());
    if (p.weights.clearance != 0) {
      const CellIndex ci = map.index(b.xy());
      c += p.weights.clearance / std::max(static_cast<double>(sigma(ci.ix, ci.iy)), p.minClearance);
    }
    if (p.weights.margin != 0) {  // l_4: the sole grown cell by cell while its cells stay level
      const auto level = [&](double extra) {
        const OrientedRect r{b.xy(), b.theta, foot.length + 2 * (p.footprintMargin + extra),
                             foot.width + 2 * (p.footprintMargin + extra)};
        for (const CellIndex& ci : cellsUnderRect(map, r)) {
          const float z = map.at(ci);
          if (!std::isfinite(z) || std::abs(z - b.position.z()) > p.heightTolerance) return false;
        }
        return true;
      };
      double m = 0;
      if (level(0))
        while (m + map.resolution() <= p.maxMargin + 1e-9 && level(m + map.resolution()))
          m += map.resolution();
      c += p.weights.margin / std::max(m, p.minMargin);
    }
  }
  return c;
}

}  // namespace wos::planning::ptest
