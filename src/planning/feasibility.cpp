#include "wos/planning/feasibility.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"
#include "wos/terrain/clearance_map.hpp"

namespace wos::planning {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr float kNaNF = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Slack on "strictly above the ground" comparisons of the swing check [m].
constexpr double kSwingEps = 1e-6;
// Slack on the R2 limits (primitives sit exactly on them) [m or rad].
constexpr double kLimitEps = 1e-9;

// Square max-filter of half-width k cells; unknown (NaN) cells and the outside count as +inf.
std::vector<float> squareMax(const std::vector<float>& z, int nx, int ny, int k) {
  std::vector<float> tmp(z.size()), out(z.size());
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      float m = (ix - k < 0 || ix + k >= nx) ? kInfF : -kInfF;
      for (int j = std::max(0, ix - k); j <= std::min(nx - 1, ix + k) && m < kInfF; ++j) {
        const float v = z[j + nx * iy];
        m = std::isnan(v) ? kInfF : std::max(m, v);
      }
      tmp[ix + nx * iy] = m;
    }
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      float m = (iy - k < 0 || iy + k >= ny) ? kInfF : -kInfF;
      for (int j = std::max(0, iy - k); j <= std::min(ny - 1, iy + k) && m < kInfF; ++j)
        m = std::max(m, tmp[ix + nx * j]);
      out[ix + nx * iy] = m;
    }
  return out;
}

std::vector<float> flatten(const Eigen::MatrixXf& m) {
  return std::vector<float>(m.data(), m.data() + m.size());  // column-major: ix + nx * iy
}

}  // namespace

SensedHeight determineFootstepHeight(const FootprintSurvey& s, double conjecturedZ,
                                     const SensedHeightRule& rule) {
  SensedHeight h;
  const int n = s.known + s.unknown;
  // n_k / (n_k + n_u) > n-bar, written without a division.
  h.known = n > 0 && s.known > rule.knownFraction * n;
  h.z = h.known ? s.mean : conjecturedZ;
  // |z_k - z| <= z-bar for every known z_k: the extreme ones decide.
  h.feasible = s.holes == 0 && (s.known == 0 || (s.maxZ - h.z <= rule.heightTolerance &&
                                                 h.z - s.minZ <= rule.heightTolerance));
  return h;
}

FeasibilityChecker::FeasibilityChecker(std::shared_ptr<const ElevationMap> map,
                                       const PlannerParameters& params, const FootGeometry& foot,
                                       UnknownCells unknown, double supportTolerance)
    : map_(std::move(map)),
      params_(params),
      foot_(foot),
      unknown_(unknown),
      supportTolerance_(supportTolerance) {
  const auto t0 = std::chrono::steady_clock::now();
  res_ = map_->resolution();
  origin_ = map_->origin();
  nx_ = map_->cellsX();
  ny_ = map_->cellsY();
  z_ = flatten(map_->elevationLayer());
  obstacle_ = z_;
  if (unknown_ == UnknownCells::Ignored)
    for (float& z : obstacle_)
      if (std::isnan(z)) z = -kInfF;
  footLength_ = foot_.length + 2 * params_.footprintMargin;
  footWidth_ = foot_.width + 2 * params_.footprintMargin;
  footCircumradius_ = 0.5 * std::hypot(footLength_, footWidth_);
  // A swing sample's rectangle grows by at most res/2 per side, its circumradius by res/sqrt(2).
  footHalf_ = static_cast<int>(std::ceil((footCircumradius_ + res_) / res_)) + 1;
  bodyHalf_ = static_cast<int>(std::ceil(params_.body.rB / res_)) + 1;
  maxFoot_ = squareMax(obstacle_, nx_, ny_, footHalf_);
  {
    // The fast path of R1 (footstepHeight, surveyFootprint). An exact distance to the nearest cell
    // at another height would cost one distance transform per height level: a handful on a
    // rasterised map, but computeClearance bins a fused noisy map into 128 levels, which takes
    // about a second and is then no longer exact.
    // flatAround_: every cell of the square of half-width footHalf_ (it contains the disc of
    // radius R + res sqrt2 about the cell's centre, which holds every cell a footprint centred in
    // the cell overlaps) is ground, all within height_tolerance of each other. Non-ground cells and
    // the outside count as +inf in both the max and the negated min.
    std::vector<float> up(z_.size()), down(z_.size());
    for (std::size_t i = 0; i < z_.size(); ++i) {
      const bool ground = ElevationMap::isGround(z_[i]);
      up[i] = ground ? z_[i] : kNaNF;
      down[i] = ground ? -z_[i] : kNaNF;
    }
    const std::vector<float> hi = squareMax(up, nx_, ny_, footHalf_);
    const std::vector<float> negLo = squareMax(down, nx_, ny_, footHalf_);
    flatAround_.resize(z_.size());
    for (std::size_t i = 0; i < z_.size(); ++i)
      flatAround_[i] = hi[i] + negLo[i] <= params_.heightTolerance ? 1 : 0;
  }
  maxBody_ = squareMax(obstacle_, nx_, ny_, bodyHalf_);
  if (params_.weights.clearance != 0) {  // l_3 is used: no lazy computation on the hot path
    clearance_ = flatten(
        computeClearance(*map_, std::max(params_.kinematics.dzMinus, params_.kinematics.dzPlus)));
    clearanceReady_ = true;
    // landingTerm() is w3 / max(c, min_clearance) with c one of these floats, or 0 off the map.
    float cMax = 0.0f;
    for (float c : clearance_) cMax = std::max(cMax, c);
    minLandingTerm_ =
        params_.weights.clearance / std::max(static_cast<double>(cMax), params_.minClearance);
  }
  // l_4 >= 1 / max(max_margin, min_margin): footholdMargin() never exceeds max_margin.
  if (params_.weights.margin != 0)
    minLandingTerm_ += params_.weights.margin / std::max(params_.maxMargin, params_.minMargin);
  // Column range maxima (transposed: iy + ny * ix) over runs of 1, 2, 4, 8 cells; unknown cells
  // (NaN) count as +inf, as they collide.
  colMax_[0].resize(obstacle_.size());
  for (int ix = 0; ix < nx_; ++ix)
    for (int iy = 0; iy < ny_; ++iy) {
      const float v = obstacle_[static_cast<std::size_t>(ix + nx_ * iy)];
      colMax_[0][static_cast<std::size_t>(iy + ny_ * ix)] = std::isnan(v) ? kInfF : v;
    }
  for (std::size_t k = 1; k < colMax_.size(); ++k) {
    const std::vector<float>& a = colMax_[k - 1];
    std::vector<float>& b = colMax_[k];
    b = a;
    const int half = 1 << (k - 1);
    for (int ix = 0; ix < nx_; ++ix)
      for (int iy = 0; iy + half < ny_; ++iy) {
        const auto i = static_cast<std::size_t>(iy + ny_ * ix);
        b[i] = std::max(a[i], a[i + static_cast<std::size_t>(half)]);
      }
  }
  precomputeSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

OrientedRect FeasibilityChecker::footprint(const Vec2& xy, double yaw, double extra) const {
  return {xy, yaw, footLength_ + 2 * extra, footWidth_ + 2 * extra};
}

std::optional<double> FeasibilityChecker::footstepHeight(const Vec2& xy, double yaw) const {
  const CellIndex c0 = map_->index(xy);
  const float z0 = cellZ(c0.ix, c0.iy);
  if (!ElevationMap::isGround(z0)) return std::nullopt;
  if (flatAt(c0)) return z0;  // every cell the footprint can overlap is ground at z0
  const double tol = params_.heightTolerance;
  const bool ok = map_->forEachCellIn(footprint(xy, yaw), [&](const CellIndex& c) {
    const float z = cellZ(c.ix, c.iy);
    return ElevationMap::isGround(z) && std::abs(z - z0) <= tol;
  });
  if (!ok) return std::nullopt;
  return z0;
}

FeasibilityChecker::OffLevel FeasibilityChecker::offLevel(const Vec2& xy, double yaw, float z0,
                                                          int stopAt, const LevelRule& rule) const {
  // The cells whose centres lie in the footprint grown by the target margin and by half a cell's
  // extent on the footprint's axes (so that every cell the grown footprint overlaps with
  // positive area is seen). A cell counts as under the sole if its square and the footprint
  // overlap on the footprint's own axes (a separating-axis test on those two axes only: it may
  // count a corner cell the sole misses, never the reverse). The cells are visited over the
  // grown footprint's bounding box with a centre test, not with forEachCellIn's exact strips:
  // this is a heuristic's objective, and the verdict is always the exact R1.
  const Vec2 h = soleReach(yaw);
  const double hx = h.x(), hy = h.y();
  const double m = params_.adjustment.targetMargin;
  // Cells under the sole that no shift along one axis within the window can clear must be
  // cleared along the other: the shifts they need, by direction (ahead, behind, left, right).
  const double window = params_.adjustment.maxShift;
  double needBack = 0, needAhead = 0, needRight = 0, needLeft = 0;
  OffLevel o;
  forEachCellCentreIn(xy, yaw, Vec2(hx + m, hy + m), [&](int ix, int iy, double u, double v) {
    const float z = cellZ(ix, iy);
    if (rule.onLevel(z, z0)) return true;
    // On a sensed map an unknown cell is no edge (R1 leaves it out) but a known height needs
    // n-bar of the sole known: it pushes like a cell of the margin ring.
    const bool under = std::abs(u) < hx && std::abs(v) < hy && !(rule.sensed && std::isnan(z));
    const int w = under ? 1024 : 1;
    if (under) {
      if (hy - std::abs(v) > window)  // only a shift along u clears it
        (u > 0 ? needBack : needAhead) = std::max(u > 0 ? needBack : needAhead, hx - std::abs(u));
      if (hx - std::abs(u) > window)  // only a shift along v clears it
        (v > 0 ? needRight : needLeft) = std::max(v > 0 ? needRight : needLeft, hy - std::abs(v));
    }
    o.score += w;
    o.pushU -= u > 0 ? w : -w;  // away from the cell, along the sole's axes
    o.pushV -= v > 0 ? w : -w;
    return o.score < stopAt;
  });
  if (o.score >= stopAt) return o;
  // No shift within the window clears them all: one needs more than the window, or cells on
  // both sides need shifts in opposite directions.
  o.fixed = needBack > window || needAhead > window || needRight > window || needLeft > window ||
            (needBack > 0 && needAhead > 0) || (needRight > 0 && needLeft > 0);
  return o;
}

std::optional<Footstep> FeasibilityChecker::adjustFoothold(const Footstep& nominal,
                                                           const Footstep& previous) const {
  LevelRule rule;
  rule.tolerance = rule.clusterTolerance = params_.heightTolerance;
  return adjustOnLevel(nominal, previous, rule);
}

std::optional<Footstep> FeasibilityChecker::adjustFoothold(const Footstep& nominal,
                                                           const Footstep& previous,
                                                           const SensedHeightRule& sensed,
                                                           double conjecturedZ) const {
  LevelRule rule;
  rule.tolerance = 0.5 * sensed.heightTolerance;
  rule.clusterTolerance = sensed.heightTolerance;
  rule.sensed = &sensed;
  rule.conjecturedZ = conjecturedZ;
  return adjustOnLevel(nominal, previous, rule);
}

std::optional<Footstep> FeasibilityChecker::adjustOnLevel(const Footstep& nominal,
                                                          const Footstep& previous,
                                                          const LevelRule& rule) const {
  const FootholdAdjustment& a = params_.adjustment;
  // z0: the level most of the footprint's cells are on (at most kLevels levels are told apart;
  // a footprint over more is not "near a standable area"). On a sensed map a level is the mean
  // of its cluster's heights.
  constexpr int kLevels = 6;
  std::array<float, kLevels> level{};
  std::array<double, kLevels> sum{};
  std::array<int, kLevels> count{};
  int levels = 0, cells = 0;
  const double tol = rule.tolerance;
  bool few = true;
  forEachCellCentreIn(nominal.xy(), nominal.theta, soleReach(nominal.theta),
                      [&](int ix, int iy, double, double) {  // offLevel's test of "under"
                        const float z = cellZ(ix, iy);
                        if (rule.sensed && std::isnan(z)) return true;  // R1 leaves them out
                        ++cells;
                        if (!ElevationMap::isGround(z)) return true;
                        int k = 0;
                        while (k < levels && std::abs(z - level[static_cast<std::size_t>(k)]) >
                                                 rule.clusterTolerance)
                          ++k;
                        if (k == kLevels) return few = false;
                        if (k == levels) level[static_cast<std::size_t>(levels++)] = z;
                        ++count[static_cast<std::size_t>(k)];
                        sum[static_cast<std::size_t>(k)] += z;
                        return true;
                      });
  if (!few || levels == 0) return std::nullopt;
  const auto top = static_cast<std::size_t>(
      std::max_element(count.begin(), count.begin() + levels) - count.begin());
  // Under 60 % of the sole (on a sensed map: of its cells not unknown) on z0.
  if (5 * count[top] < 3 * cells) return std::nullopt;
  const float z0 = rule.sensed ? static_cast<float>(sum[top] / count[top]) : level[top];
  // A cell under the sole above B's base (z_b over z0, a wall): a sole moved beside it by a few
  // centimetres leaves it within r_b of the stance almost always, so the search is not worth it.
  for (int k = 0; k < levels; ++k)
    if (level[static_cast<std::size_t>(k)] > z0 + params_.body.zB) return std::nullopt;

  // The wiggle: from a start pose, move the sole along each of its own axes away from the side
  // with more (weighted) off-level cells, by `step`, while the score falls; halve the step when
  // it does not, down to a quarter cell. First from the nominal yaw, then (if R1 still fails)
  // from the nominal pose turned by +-min(0.05 rad, foothold_max_rotation).
  const double cn = std::cos(nominal.theta), sn = std::sin(nominal.theta);
  const auto inWindow = [&](const Footstep& g) {
    const Vec2 d = g.xy() - nominal.xy();  // in the nominal footstep's frame
    return std::abs(cn * d.x() + sn * d.y()) <= a.maxShift + kLimitEps &&
           std::abs(-sn * d.x() + cn * d.y()) <= a.maxShift + kLimitEps &&
           std::abs(angleDiff(g.theta, nominal.theta)) <= a.maxRotation + kLimitEps;
  };
  int residual = 0;  // cells under the sole still off z0 where the last wiggle stopped
  const auto wiggle = [&](double dtheta) -> std::optional<Footstep> {
    Footstep f = nominal;
    f.position.z() = z0;
    f.theta = wrapAngle(nominal.theta + dtheta);
    if (dtheta != 0 && (!inWindow(f) || !kinematicallyAdmissible(f, previous))) return std::nullopt;
    OffLevel o = offLevel(f.xy(), f.theta, z0, std::numeric_limits<int>::max(), rule);
    if (o.fixed) {  // a wall or a rod under the middle of the sole: no shift clears it
      residual = std::numeric_limits<int>::max();
      return std::nullopt;
    }
    double step = res_;
    for (int k = 0; k < 10 && o.score > 0; ++k) {
      const double du = o.pushU > 0 ? step : (o.pushU < 0 ? -step : 0.0);
      const double dv = o.pushV > 0 ? step : (o.pushV < 0 ? -step : 0.0);
      if (du == 0 && dv == 0) break;
      const double c = std::cos(f.theta), s = std::sin(f.theta);
      Footstep g = f;
      g.position.x() += c * du - s * dv;
      g.position.y() += s * du + c * dv;
      const OffLevel og = (inWindow(g) && kinematicallyAdmissible(g, previous))
                              ? offLevel(g.xy(), g.theta, z0, o.score, rule)
                              : OffLevel{std::numeric_limits<int>::max(), 0, 0, false};
      if (og.score < o.score) {
        f = g;
        o = og;
      } else if (step > 0.3 * res_) {
        step *= 0.5;
      } else {
        break;
      }
    }
    if (o.score >= 1024) return std::nullopt;  // cells under the sole still off z0
    if (rule.sensed) {                         // the on-line R1, at a known height on z0
      const SensedHeight h = sensedHeight(f.xy(), f.theta, rule.conjecturedZ, *rule.sensed);
      if (!h.feasible || !h.known || std::abs(h.z - z0) > tol) return std::nullopt;
      f.position.z() = h.z;
      return f;
    }
    const auto z = footstepHeight(f.xy(), f.theta);  // the exact R1
    if (!z || std::abs(*z - z0) > tol) return std::nullopt;
    f.position.z() = *z;
    return f;
  };
  if (auto f = wiggle(0.0)) return f;
  // Turning helps a sole that the shifts left within a few cells of fitting (a corner over an
  // edge); a larger remainder is not worth two more wiggles.
  const double turn = std::min(a.maxRotation, 0.05);
  if (turn <= 0 || residual > 4) return std::nullopt;
  for (double dtheta : {turn, -turn})
    if (auto f = wiggle(dtheta)) return f;
  return std::nullopt;
}

FootprintSurvey FeasibilityChecker::surveyFootprint(const Vec2& xy, double yaw) const {
  FootprintSurvey s;
  const CellIndex c0 = map_->index(xy);
  const float z0 = cellZ(c0.ix, c0.iy);
  // The fast path of footstepHeight: no cell at another height (unknown and holes included)
  // within reach, so every overlapped cell is ground within height_tolerance of z0.
  if (ElevationMap::isGround(z0) && flatAt(c0)) {
    s.known = 1;
    s.mean = s.minZ = s.maxZ = z0;
    return s;
  }
  return surveyRect(footprint(xy, yaw));
}

FootprintSurvey FeasibilityChecker::surveyRect(const OrientedRect& rect) const {
  FootprintSurvey s;
  double sum = 0.0;
  s.minZ = std::numeric_limits<double>::infinity();
  s.maxZ = -s.minZ;
  map_->forEachCellIn(rect, [&](const CellIndex& c) {
    const float z = cellZ(c.ix, c.iy);
    if (std::isnan(z)) {
      ++s.unknown;
    } else if (std::isinf(z)) {
      ++s.holes;  // -inf (a +inf cell never occurs on a map; it would be no ground either)
    } else {
      ++s.known;
      sum += z;
      s.minZ = std::min(s.minZ, static_cast<double>(z));
      s.maxZ = std::max(s.maxZ, static_cast<double>(z));
    }
    return true;
  });
  if (s.known > 0) {
    s.mean = sum / s.known;
  } else {
    s.minZ = s.maxZ = 0.0;
  }
  return s;
}

bool FeasibilityChecker::kinematicallyAdmissible(const Footstep& next,
                                                 const Footstep& previous) const {
  const PlannerParameters& p = params_;
  if (next.foot == previous.foot) return false;  // identities alternate
  const double c = std::cos(previous.theta), s = std::sin(previous.theta);
  const Vec2 d = next.xy() - previous.xy();
  const double lx = c * d.x() + s * d.y();
  // Eq. (1): R^T (p^j - p^(j-1)) +- (0, ell); + when f^j is the right foot (it lies to the right).
  const double ly =
      -s * d.x() + c * d.y() + (next.foot == Foot::Right ? p.kinematics.ell : -p.kinematics.ell);
  if (lx < -p.kinematics.dxMinus - kLimitEps || lx > p.kinematics.dxPlus + kLimitEps) return false;
  if (ly < -p.kinematics.dyMinus - kLimitEps || ly > p.kinematics.dyPlus + kLimitEps) return false;
  const double dz = next.position.z() - previous.position.z();  // Eq. (2)
  if (dz < -p.kinematics.dzMinus - kLimitEps || dz > p.kinematics.dzPlus + kLimitEps) return false;
  const double dth = angleDiff(next.theta, previous.theta);  // Eq. (3)
  return dth >= -p.kinematics.dthetaMinus - kLimitEps && dth <= p.kinematics.dthetaPlus + kLimitEps;
}

double FeasibilityChecker::maxHeightIn(const OrientedRect& r, double stopAbove) const {
  // The cells of ElevationMap::forEachCellIn, column by column; each column's run of cells is
  // reduced with the range-maximum tables (two lookups per 16 cells) instead of cell by cell.
  double best = -std::numeric_limits<double>::infinity();
  const auto poly = r.corners();
  double xmin = poly[0].x(), xmax = poly[0].x();
  for (const auto& q : poly) xmin = std::min(xmin, q.x()), xmax = std::max(xmax, q.x());
  constexpr double eps = 1e-9;
  const int ix0 = static_cast<int>(std::floor((xmin + eps - origin_.x()) / res_));
  const int ix1 = static_cast<int>(std::ceil((xmax - eps - origin_.x()) / res_)) - 1;
  for (int ix = ix0; ix <= ix1; ++ix) {
    const double x0 = origin_.x() + ix * res_, x1 = x0 + res_;
    double ylo = 0, yhi = 0;
    if (!ElevationMap::stripExtent(poly, x0 + eps, x1 - eps, ylo, yhi)) continue;
    if (yhi - ylo <= 2 * eps) continue;  // touches the strip along a line only
    const int iy0 = static_cast<int>(std::floor((ylo + eps - origin_.y()) / res_));
    const int iy1 = static_cast<int>(std::ceil((yhi - eps - origin_.y()) / res_)) - 1;
    if (iy1 < iy0) continue;
    if (ix < 0 || ix >= nx_ || iy0 < 0 || iy1 >= ny_) return kInf;  // outside: unknown
    best = std::max(best, static_cast<double>(columnMax(ix, iy0, iy1)));
    if (!(best <= stopAbove)) return best;
  }
  return best;
}

float FeasibilityChecker::columnMax(int ix, int iy0, int iy1) const {
  const std::size_t col = static_cast<std::size_t>(ny_) * static_cast<std::size_t>(ix);
  float m = -kInfF;
  int lo = iy0;
  while (iy1 - lo + 1 > 16) {  // long runs: 8 cells at a time
    m = std::max(m, colMax_[3][col + static_cast<std::size_t>(lo)]);
    lo += 8;
  }
  const int len = iy1 - lo + 1;
  const int k = len >= 8 ? 3 : len >= 4 ? 2 : len >= 2 ? 1 : 0;
  const std::vector<float>& t = colMax_[static_cast<std::size_t>(k)];
  return std::max({m, t[col + static_cast<std::size_t>(lo)],
                   t[col + static_cast<std::size_t>(iy1 - (1 << k) + 1)]});
}

std::optional<double> FeasibilityChecker::swingApex(const Footstep& from,
                                                    const Footstep& to) const {
  const PlannerParameters& p = params_;
  const Vec2 a = from.xy();
  const Vec2 dxy = to.xy() - a;
  const double dth = angleDiff(to.theta, from.theta);
  const double za = from.position.z();
  // Largest distance travelled by any point of the (enlarged) sole over the whole swing.
  const double travel = dxy.norm() + footCircumradius_ * std::abs(dth);
  // Intervals of equal tau; d sigma / d tau <= kMaxProgressRate, so no point of the sole travels
  // more than `spacing` cells per interval.
  const int n = std::max(2, static_cast<int>(std::ceil(SwingTrajectory::kMaxProgressRate * travel /
                                                       (p.swing.sampleSpacing * res_))));
  const int kMax = static_cast<int>(std::floor((p.swing.hMax - p.swing.hMin) / p.swing.dh + 1e-9));
  if (kMax < 0) return std::nullopt;
  const double hTop = p.swing.hMin + kMax * p.swing.dh;
  double hReq = p.swing.hMin;  // the trajectory must use an apex of at least this
  const double zb = to.position.z();
  double s0 = 0.0, b0 = 0.0, base0 = za;
  for (int k = 0; k < n; ++k) {
    const double tau = static_cast<double>(k + 1) / n;
    // The shape of SwingTrajectory: progress sigma(tau), z(tau) = base(tau) + h bump(tau).
    const double s1 = SwingTrajectory::horizontalProgress(tau);
    const double b1 = SwingTrajectory::bump(tau);
    const double base1 = SwingTrajectory::base(tau, za, zb);
    // z(tau) = base + h b is unimodal in tau, so its minimum over the interval is at an end.
    const double zTop = std::min(base0 + hTop * b0, base1 + hTop * b1);
    const double zCur = std::min(base0 + hReq * b0, base1 + hReq * b1);
    const double sm = 0.5 * (s0 + s1);
    const Vec2 c = a + sm * dxy;
    const CellIndex ci = map_->index(c);
    // In a vertical phase (no horizontal progress) the sole is over its own lift-off or landing
    // footprint, whose cells R1 accepted as its ground: those up to supportTolerance_ above it
    // are not obstacles (on a noisy map z is their mean, or a conjecture, not their maximum).
    const double slack = s1 == s0 ? supportTolerance_ : 0.0;
    if (gridAt(maxFoot_, ci.ix, ci.iy, kInfF) > zCur + slack + kSwingEps) {
      // The rectangle at mid-interval grown by half the interval's travel holds the swept sole.
      const double grow = 0.5 * travel * (s1 - s0);
      double h = maxHeightIn(footprint(c, from.theta + sm * dth, grow), zTop + slack + kSwingEps);
      h -= slack;  // the sole's own ground may reach slack above it
      if (h > zTop + kSwingEps) return std::nullopt;
      if (h > zCur + kSwingEps) {
        if (b0 > 0) hReq = std::max(hReq, (h - kSwingEps - base0) / b0);
        if (b1 > 0) hReq = std::max(hReq, (h - kSwingEps - base1) / b1);
      }
    }
    s0 = s1;
    b0 = b1;
    base0 = base1;
  }
  const int i = hReq <= p.swing.hMin
                    ? 0
                    : static_cast<int>(std::ceil((hReq - p.swing.hMin) / p.swing.dh - 1e-9));
  if (i > kMax) return std::nullopt;
  return p.swing.hMin + i * p.swing.dh;
}

bool FeasibilityChecker::bodyCollisionFree(const Footstep& a, const Footstep& b) const {
  const Vec2 m = 0.5 * (a.xy() + b.xy());
  const double top = 0.5 * (a.position.z() + b.position.z()) + params_.body.zB;
  const CellIndex c0 = map_->index(m);
  const bool midpointFree = gridAt(maxBody_, c0.ix, c0.iy, kInfF) < top ||
                            map_->forEachCellInDisc(m, params_.body.rB, [&](const CellIndex& c) {
                              return obstacleZ(c.ix, c.iy) < top;  // NaN (unknown, blocking) fails
                            });
  if (!midpointFree || params_.body.rS <= 0.0) return midpointFree;
  // The support body disc about the landing b (the torso over b in the next single support).
  const double topB = b.position.z() + params_.body.zS;
  const CellIndex cb = map_->index(b.xy());
  if (params_.body.rS <= params_.body.rB && gridAt(maxBody_, cb.ix, cb.iy, kInfF) < topB)
    return true;
  return map_->forEachCellInDisc(b.xy(), params_.body.rS,
                                 [&](const CellIndex& c) { return obstacleZ(c.ix, c.iy) < topB; });
}

SwingTrajectory FeasibilityChecker::trajectory(const Footstep& from, const Footstep& to,
                                               double h) const {
  SwingTrajectory t;
  t.from = from;
  t.to = to;
  t.apexHeight = h;
  t.singleSupportDuration = params_.singleSupportDuration;
  t.doubleSupportDuration = params_.doubleSupportDuration;
  return t;
}

double FeasibilityChecker::clearance(const Vec2& p) const {
  if (!clearanceReady_)
    std::call_once(clearanceOnce_, [this]() {
      clearance_ = flatten(
          computeClearance(*map_, std::max(params_.kinematics.dzMinus, params_.kinematics.dzPlus)));
    });
  const CellIndex c = map_->index(p);
  return gridAt(clearance_, c.ix, c.iy, 0.0f);
}

double FeasibilityChecker::footholdMargin(const Footstep& f) const {
  const double z0 = f.position.z(), tol = params_.heightTolerance;
  const auto flat = [&](double extra) {
    return map_->forEachCellIn(footprint(f.xy(), f.theta, extra), [&](const CellIndex& c) {
      const float z = cellZ(c.ix, c.iy);
      return ElevationMap::isGround(z) && std::abs(z - z0) <= tol;
    });
  };
  if (!flat(0.0)) return 0.0;
  const int most = static_cast<int>(std::floor(params_.maxMargin / res_ + 1e-9));
  int k = 0;
  while (k < most && flat((k + 1) * res_)) ++k;
  return k * res_;
}

double FeasibilityChecker::landingTerm(const Footstep& landing) const {
  const EdgeCostWeights& w = params_.weights;
  double t = 0.0;
  if (w.clearance != 0)
    t += w.clearance / std::max(clearance(landing.xy()), params_.minClearance);  // Eq. (7)
  if (w.margin != 0) t += w.margin / std::max(footholdMargin(landing), params_.minMargin);
  return t;
}

double FeasibilityChecker::edgeCost(const Footstep& swingFrom, const Footstep& landing,
                                    double landingTerm) const {
  const EdgeCostWeights& w = params_.weights;
  double l = w.steps;  // Eq. (5)
  if (w.height != 0)
    l += w.height * std::abs(landing.position.z() - swingFrom.position.z());  // Eq. (6)
  if (w.usesLandingTerm()) l += landingTerm;                                  // Eq. (7) and l_4
  return l;
}

double FeasibilityChecker::edgeCost(const Footstep& swingFrom, const Footstep& landing) const {
  return edgeCost(swingFrom, landing, landingTerm(landing));
}

}  // namespace wos::planning
