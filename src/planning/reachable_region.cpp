#include "wos/planning/reachable_region.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

namespace wos::planning {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr std::int32_t kNone = -1;
// Slack on the R2 limits, as in FeasibilityChecker [m].
constexpr double kLimitEps = 1e-9;

struct Offset {
  int dx, dy;
};

}  // namespace

ReachableRegion::ReachableRegion(const FeasibilityChecker& checker, const Stance& start) {
  const auto t0 = std::chrono::steady_clock::now();
  const ElevationMap& map = checker.map();
  const PlannerParameters& p = checker.parameters();
  nx_ = map.cellsX();
  ny_ = map.cellsY();
  res_ = map.resolution();
  origin_ = map.origin();
  // On-line maps (unknown cells conjectured free) are not handled: the region stays invalid.
  if (checker.unknownCells() != UnknownCells::Blocking || nx_ <= 0 || ny_ <= 0) return;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  const Eigen::MatrixXf& elev = map.elevationLayer();
  const float* z = elev.data();  // ix + nx iy
  const float tol = static_cast<float>(p.heightTolerance);

  // R1: the cells whose centres lie within w/2 - r/sqrt2 of a cell's centre overlap the enlarged
  // sole's inscribed disc wherever the sole's centre lies in that cell.
  const double width = checker.footprint(Vec2::Zero(), 0.0).width;
  const double halfWidth = 0.5 * width;
  std::vector<Offset> disc{{0, 0}};
  // R3 (i): cell d is within w/2 of *every* point of cell c iff r |offset| < w/2 (the farthest
  // point of c from d's square lies |dx| r and |dy| r from it along the axes): a sole whose
  // centre is anywhere in c overlaps d.
  std::vector<Offset> forbid{{0, 0}};
  {
    const double rIn = halfWidth - res_ / std::sqrt(2.0) - 1e-6;
    const int k = static_cast<int>(std::ceil(halfWidth / res_)) + 1;
    for (int dy = -k; dy <= k; ++dy)
      for (int dx = -k; dx <= k; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const double d = res_ * std::sqrt(static_cast<double>(dx * dx + dy * dy));
        if (d <= rIn) disc.push_back({dx, dy});
        if (d < halfWidth - 1e-9) forbid.push_back({dx, dy});
      }
  }
  const auto inside = [&](int ix, int iy) { return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_; };
  const auto at = [&](int ix, int iy) { return static_cast<std::size_t>(ix + nx_ * iy); };

  // Standable cells and, per cell, the highest obstacle every sole centred in it overlaps
  // (unknown and outside the map: +inf, they block off-line; holes: -inf).
  const auto heightAt = [&](int ix, int iy) {
    return inside(ix, iy) ? z[at(ix, iy)] : ElevationMap::kUnknown;
  };
  std::vector<std::uint8_t> standable(n, 0);
  std::vector<float> blockZ(n, -kInfF);
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const float zc = z[at(ix, iy)];
      bool ok = ElevationMap::isGround(zc);
      for (std::size_t j = 0; j < disc.size() && ok; ++j) {
        const float zd = heightAt(ix + disc[j].dx, iy + disc[j].dy);
        ok = ElevationMap::isGround(zd) && std::abs(zd - zc) <= tol;
      }
      standable[at(ix, iy)] = ok ? 1 : 0;
      float hi = -kInfF;
      for (const Offset& o : forbid) {
        const float zd = heightAt(ix + o.dx, iy + o.dy);
        hi = std::isnan(zd) ? kInfF : std::max(hi, zd);
        if (hi == kInfF) break;
      }
      blockZ[at(ix, iy)] = hi;
    }

  const auto cellOf = [&](const Vec2& q) {
    const CellIndex c = map.index(q);
    return inside(c.ix, c.iy) ? static_cast<std::int32_t>(at(c.ix, c.iy)) : kNone;
  };
  const std::int32_t startA = cellOf(start.swing.xy()), startB = cellOf(start.support.xy());
  if (startA == kNone || startB == kNone || !standable[static_cast<std::size_t>(startA)] ||
      !standable[static_cast<std::size_t>(startB)])
    return;

  // Components: standable cells joined through 8 neighbours within height_tolerance.
  std::vector<std::int32_t> comp(n, kNone);
  std::vector<float> compLo, compHi;
  std::vector<std::int32_t> stack;
  for (std::size_t i = 0; i < n; ++i) {
    if (!standable[i] || comp[i] != kNone) continue;
    const auto id = static_cast<std::int32_t>(compLo.size());
    compLo.push_back(z[i]);
    compHi.push_back(z[i]);
    comp[i] = id;
    stack.assign(1, static_cast<std::int32_t>(i));
    while (!stack.empty()) {
      const std::int32_t c = stack.back();
      stack.pop_back();
      const int cx = c % nx_, cy = c / nx_;
      const float zc = z[static_cast<std::size_t>(c)];
      compLo[static_cast<std::size_t>(id)] = std::min(compLo[static_cast<std::size_t>(id)], zc);
      compHi[static_cast<std::size_t>(id)] = std::max(compHi[static_cast<std::size_t>(id)], zc);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = cx + dx, jy = cy + dy;
          if (!inside(jx, jy)) continue;
          const std::size_t j = at(jx, jy);
          if (standable[j] && comp[j] == kNone && std::abs(z[j] - zc) <= tol) {
            comp[j] = id;
            stack.push_back(static_cast<std::int32_t>(j));
          }
        }
    }
  }
  components_ = compLo.size();

  // Boundary cells: a standable cell with an 8-neighbour outside its component.
  std::vector<std::vector<std::int32_t>> boundary(components_);
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const std::size_t i = at(ix, iy);
      if (comp[i] == kNone) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          edge = !inside(jx, jy) || comp[at(jx, jy)] != comp[i];
        }
      if (edge) boundary[static_cast<std::size_t>(comp[i])].push_back(static_cast<std::int32_t>(i));
    }

  // A step of one foot: |dxy| <= twice the reach of Eq. (1), |dz| <= twice max Delta_z (Eq. 2).
  const double reachR2 =
      std::hypot(std::max(p.kinematics.dxMinus, p.kinematics.dxPlus),
                 p.kinematics.ell + std::max(p.kinematics.dyMinus, p.kinematics.dyPlus)) +
      2 * kLimitEps;
  const double stepDz =
      2 * std::max(p.kinematics.dzMinus, p.kinematics.dzPlus) + 2 * kLimitEps;  // [m]
  // Between the last cell of the start component and the first of the end component, the
  // centre's straight path crosses a digital line of 8-neighbours, one cell per column (or row),
  // each holding a point of the path: at most |dxy| / r + 1 moves.
  const int maxMoves = static_cast<int>(std::ceil(2 * reachR2 / res_)) + 1;
  const auto dzOk = [&](std::size_t a, std::size_t b) {
    return compLo[b] - compHi[a] <= stepDz && compLo[a] - compHi[b] <= stepDz;
  };
  // The highest the sole gets on a step between components a and b (SwingTrajectory) [m].
  const auto ceilingOf = [&](std::size_t a, std::size_t b) {
    return std::max(compHi[a], compHi[b]) + static_cast<float>(p.swing.hMax);
  };

  std::vector<std::uint8_t> reached(components_, 0);
  std::deque<std::int32_t> queue;
  for (const std::int32_t s : {startA, startB}) {
    const std::int32_t c = comp[static_cast<std::size_t>(s)];
    if (!reached[static_cast<std::size_t>(c)]) {
      reached[static_cast<std::size_t>(c)] = 1;
      queue.push_back(c);
    }
  }
  // Flights: breadth-first from every boundary cell of a reached component A through cells no
  // sole can overlap an obstacle from (blockZ <= ceiling), at most maxMoves moves; a standable
  // cell of another component B met on the way joins B if Eq. (2) allows and the ceiling is B's.
  // One search per ceiling max(z_A, z_B) + h_max among A's candidate components B.
  std::vector<std::uint8_t> visited(n, 0);  // by the current search
  std::vector<std::int32_t> frontier, next, touched;
  std::vector<float> ceilings;
  while (!queue.empty()) {
    const auto ua = static_cast<std::size_t>(queue.front());
    queue.pop_front();
    ceilings.clear();
    for (std::size_t ub = 0; ub < components_; ++ub)
      if (!reached[ub] && dzOk(ua, ub)) ceilings.push_back(ceilingOf(ua, ub));
    std::sort(ceilings.begin(), ceilings.end());
    ceilings.erase(std::unique(ceilings.begin(), ceilings.end()), ceilings.end());
    for (const float ceiling : ceilings) {
      for (const std::int32_t c : touched) visited[static_cast<std::size_t>(c)] = 0;
      touched.clear();
      frontier = boundary[ua];
      for (const std::int32_t c : frontier) {
        visited[static_cast<std::size_t>(c)] = 1;
        touched.push_back(c);
      }
      for (int m = 1; m <= maxMoves && !frontier.empty(); ++m) {
        next.clear();
        for (const std::int32_t c : frontier) {
          const int cx = c % nx_, cy = c / nx_;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int jx = cx + dx, jy = cy + dy;
              if ((dx == 0 && dy == 0) || !inside(jx, jy)) continue;
              const std::size_t j = at(jx, jy);
              if (visited[j] || comp[j] == static_cast<std::int32_t>(ua)) continue;
              visited[j] = 1;
              touched.push_back(static_cast<std::int32_t>(j));
              if (comp[j] != kNone) {  // a landing on B
                const auto ub = static_cast<std::size_t>(comp[j]);
                if (!reached[ub] && dzOk(ua, ub) && ceilingOf(ua, ub) >= ceiling) {
                  reached[ub] = 1;
                  queue.push_back(static_cast<std::int32_t>(ub));
                }
              }
              if (blockZ[j] <= ceiling) next.push_back(static_cast<std::int32_t>(j));  // flown over
            }
        }
        frontier.swap(next);
      }
    }
  }

  reachable_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (comp[i] != kNone && reached[static_cast<std::size_t>(comp[i])]) {
      reachable_[i] = 1;
      cells_.push_back(static_cast<std::int32_t>(i));
    }
  reachedComponents_ = static_cast<std::size_t>(std::count(reached.begin(), reached.end(), 1));
  valid_ = true;
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool ReachableRegion::mayReach(const Vec2& p) const {
  if (!valid_) return true;
  const int ix = static_cast<int>(std::floor((p.x() - origin_.x()) / res_));
  const int iy = static_cast<int>(std::floor((p.y() - origin_.y()) / res_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  return reachable_[static_cast<std::size_t>(ix + nx_ * iy)] != 0;
}

bool ReachableRegion::mayReach(const GoalRegion& g) const {
  if (!valid_) return true;
  const int ix0 =
      std::max(0, static_cast<int>(std::floor((g.center.x() - g.radius - origin_.x()) / res_)));
  const int ix1 = std::min(
      nx_ - 1, static_cast<int>(std::floor((g.center.x() + g.radius - origin_.x()) / res_)));
  const int iy0 =
      std::max(0, static_cast<int>(std::floor((g.center.y() - g.radius - origin_.y()) / res_)));
  const int iy1 = std::min(
      ny_ - 1, static_cast<int>(std::floor((g.center.y() + g.radius - origin_.y()) / res_)));
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      if (!reachable_[static_cast<std::size_t>(ix + nx_ * iy)]) continue;
      // The point of the cell nearest the disc's centre.
      const Vec2 lo = origin_ + res_ * Vec2(ix, iy);
      const Vec2 q(std::clamp(g.center.x(), lo.x(), lo.x() + res_),
                   std::clamp(g.center.y(), lo.y(), lo.y() + res_));
      if ((q - g.center).norm() <= g.radius) return true;
    }
  return false;
}

std::vector<std::int32_t> ReachableRegion::cellsIn(const Bounds& b) const {
  std::vector<std::int32_t> out;
  for (const std::int32_t c : cells_) {
    const Vec2 centre = cellCorner(c) + Vec2(0.5 * res_, 0.5 * res_);
    if (b.contains(centre)) out.push_back(c);
  }
  return out;
}

Vec2 ReachableRegion::cellCorner(std::int32_t index) const {
  return origin_ + res_ * Vec2(index % nx_, index / nx_);
}

}  // namespace wos::planning
