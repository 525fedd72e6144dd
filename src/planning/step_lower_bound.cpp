#include "wos/planning/step_lower_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace wos::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Slack on a move's length [m]: a point lies within ~1e-15 m of the cell index() gives it.
constexpr double kReachSlack = 1e-6;
// Slack on R2's limits (feasibility.cpp accepts 1e-9 beyond each) [m or rad].
constexpr double kLimitSlack = 1e-9;

double toSteps(std::int32_t h) {
  return h == StepLowerBound::kUnreachable ? kInf : static_cast<double>(h);
}

// The largest |a + R(d) b| over a in box A, b in box B (corners: the norm is convex in (a, b)),
// d in [d0, d1] on a grid, plus the grid's worst error (d/dd |a + R(d) b| <= |b|).
double twoStepReach(const Vec2& aLo, const Vec2& aHi, const Vec2& bLo, const Vec2& bHi, double d0,
                    double d1) {
  const Vec2 as[4] = {aLo, {aLo.x(), aHi.y()}, {aHi.x(), aLo.y()}, aHi};
  const Vec2 bs[4] = {bLo, {bLo.x(), bHi.y()}, {bHi.x(), bLo.y()}, bHi};
  double bMax = 0.0;
  for (const Vec2& b : bs) bMax = std::max(bMax, b.norm());
  constexpr int kGrid = 4000;
  const double step = (d1 - d0) / kGrid;
  double best = 0.0;
  for (int k = 0; k <= kGrid; ++k) {
    const double d = d0 + k * step;
    const double c = std::cos(d), s = std::sin(d);
    for (const Vec2& a : as)
      for (const Vec2& b : bs)
        best = std::max(best, (a + Vec2(c * b.x() - s * b.y(), s * b.x() + c * b.y())).norm());
  }
  return best + 0.5 * step * bMax + kReachSlack;
}

}  // namespace

StepReach StepReach::ofCatalogue(const PrimitiveCatalogue& u) {
  StepReach r;
  for (Foot sup : {Foot::Right, Foot::Left})
    for (const Primitive& a : u.forSupport(sup)) {
      r.one = std::max(r.one, std::hypot(a.forward, a.lateral));
      const double c = std::cos(a.yaw), s = std::sin(a.yaw);
      // f^(j+2) - f^j in f^j's frame: a, then b in the frame of f^(j+1) (rotated by a's yaw).
      for (const Primitive& b : u.forSupport(other(sup)))
        r.two = std::max(r.two, std::hypot(a.forward + c * b.forward - s * b.lateral,
                                           a.lateral + s * b.forward + c * b.lateral));
    }
  r.one += kLimitSlack;
  r.two += kLimitSlack;
  return r;
}

StepReach StepReach::ofKinematics(const KinematicLimits& k) {
  // R2's box of f^(j+1) in f^j's frame, Eq. (1): x in [-dx-, dx+], y -+ ell in [-dy-, dy+]
  // (the left foot lands at +ell from a right support).
  const double e = kLimitSlack;
  const Vec2 leftLo(-k.dxMinus - e, k.ell - k.dyMinus - e),
      leftHi(k.dxPlus + e, k.ell + k.dyPlus + e);
  const Vec2 rightLo(-k.dxMinus - e, -k.ell - k.dyMinus - e),
      rightHi(k.dxPlus + e, -k.ell + k.dyPlus + e);
  StepReach r;
  for (const Vec2& c :
       {leftLo, leftHi, Vec2(leftLo.x(), leftHi.y()), Vec2(leftHi.x(), leftLo.y()), rightLo,
        rightHi, Vec2(rightLo.x(), rightHi.y()), Vec2(rightHi.x(), rightLo.y())})
    r.one = std::max(r.one, c.norm() + kReachSlack);
  const double d0 = -k.dthetaMinus - e, d1 = k.dthetaPlus + e;
  r.two = std::max(twoStepReach(leftLo, leftHi, rightLo, rightHi, d0, d1),
                   twoStepReach(rightLo, rightHi, leftLo, leftHi, d0, d1));
  return r;
}

StepLowerBound::StepLowerBound(const FeasibilityChecker& checker, const ReachableRegion& region,
                               const GoalRegion& goal, const StepReach& reach)
    : reach_(reach) {
  const auto t0 = std::chrono::steady_clock::now();
  const ElevationMap& m = checker.map();
  nx_ = m.cellsX();
  ny_ = m.cellsY();
  res_ = m.resolution();
  origin_ = m.origin();
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  z_.assign(n, std::numeric_limits<float>::quiet_NaN());
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const float z = m.at({ix, iy});
      // R1 needs the cell under the foot's centre to be ground; the region (if any) holds every
      // cell a footstep of a plan can lie in.
      if (ElevationMap::isGround(z) && (!region.valid() || region.mayReach(m.center({ix, iy}))))
        z_[static_cast<std::size_t>(ix + nx_ * iy)] = z;
    }
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const auto i = static_cast<std::size_t>(ix + nx_ * iy);
      if (std::isnan(z_[i])) continue;
      const Vec2 lo = origin_ + res_ * Vec2(ix, iy);
      const Vec2 q(std::clamp(goal.center.x(), lo.x(), lo.x() + res_),
                   std::clamp(goal.center.y(), lo.y(), lo.y() + res_));
      if ((q - goal.center).norm() <= goal.radius + kReachSlack)
        goal_.push_back(static_cast<std::int32_t>(i));
    }
  // Cell offsets whose squares come within `d` of each other: any two points of the cells are
  // then possibly within d; farther offsets hold no move.
  const auto offsets = [&](double d) {
    std::vector<Offset> out;
    const int k = static_cast<int>(std::ceil(d / res_)) + 1;
    for (int dy = -k; dy <= k; ++dy)
      for (int dx = -k; dx <= k; ++dx) {
        const double gx = std::max(std::abs(dx) - 1, 0) * res_;
        const double gy = std::max(std::abs(dy) - 1, 0) * res_;
        if (std::hypot(gx, gy) <= d + kReachSlack) out.push_back({dx, dy});
      }
    return out;
  };
  // R2's Eq. (2) on every step, with R1's height tolerance (an initial footstep's z lies within
  // it of its cell's; every other footstep's z is its cell's).
  const KinematicLimits& k = checker.parameters().kinematics;
  const double slack = checker.parameters().heightTolerance + kReachSlack;
  dzLo1_ = -k.dzMinus - slack;
  dzHi1_ = k.dzPlus + slack;
  moves1_ = offsets(reach_.one);
  h1_ = search(moves1_, dzLo1_, dzHi1_);
  h2_ = search(offsets(reach_.two), 2 * dzLo1_, 2 * dzHi1_);
  goalRegion_ = goal;
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::int32_t> StepLowerBound::search(const std::vector<Offset>& moves, double dzLo,
                                                 double dzHi) const {
  std::vector<std::int32_t> h(z_.size(), kUnreachable);
  std::vector<std::int32_t> queue;
  queue.reserve(z_.size());
  for (std::int32_t g : goal_) {
    h[static_cast<std::size_t>(g)] = 0;
    queue.push_back(g);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int32_t b = queue[head];
    const int bx = b % nx_, by = b / nx_;
    const float zb = z_[static_cast<std::size_t>(b)];
    const std::int32_t next = h[static_cast<std::size_t>(b)] + 1;
    // Predecessors a of b: a move a -> b of at most the reach, with z(b) - z(a) in [dzLo, dzHi].
    for (const Offset& o : moves) {
      const int ax = bx - o.dx, ay = by - o.dy;
      if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) continue;
      const auto a = static_cast<std::size_t>(ax + nx_ * ay);
      if (h[a] != kUnreachable) continue;
      const float za = z_[a];
      if (std::isnan(za)) continue;
      const double dz = static_cast<double>(zb) - static_cast<double>(za);
      if (dz < dzLo || dz > dzHi) continue;
      h[a] = next;
      queue.push_back(static_cast<std::int32_t>(a));
    }
  }
  return h;
}

std::int32_t StepLowerBound::cellOf(const Vec2& p) const {
  const int ix = static_cast<int>(std::floor((p.x() - origin_.x()) / res_));
  const int iy = static_cast<int>(std::floor((p.y() - origin_.y()) / res_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -1;
  return ix + nx_ * iy;
}

std::int32_t StepLowerBound::at(const std::vector<std::int32_t>& h, const Vec2& p) const {
  // The least value over the cells within kWindow of p in x and y: two sums of the same
  // primitives in another order (~1e-16 m apart), which the exact A* takes as one stance, then
  // read the same value even on a cell edge, so h stays consistent along the A*'s edges.
  constexpr double kWindow = 2e-6;
  if (h.empty()) return kUnreachable;
  std::int32_t best = kUnreachable;
  for (double dx : {-kWindow, kWindow})
    for (double dy : {-kWindow, kWindow}) {
      const std::int32_t c = cellOf(p + Vec2(dx, dy));
      if (c >= 0) best = std::min(best, h[static_cast<std::size_t>(c)]);
    }
  return best;
}

double StepLowerBound::steps(const Footstep& swing, const Footstep& support,
                             bool swingByStep) const {
  if (!valid() || goalRegion_.contains(support.xy())) return 0.0;
  const std::int32_t a = cellOf(support.xy());
  if (a < 0) return kInf;
  // n steps land f^1..f^n, f^n in G. n >= H1(support): every landing is one move of <= D1.
  const double one = toSteps(hopsOne(support.xy()));
  // n even: f^n is the support's foot, n / 2 moves of <= D2 from the support.
  const double even = 2 * toSteps(hopsTwo(support.xy()));
  // n odd: f^n is the swing's foot. After a step (swingByStep), swing -> f^1 is a move of
  // <= D2, so n >= 2 H2(swing) - 1; otherwise f^1 is one move of <= D1 from the support, so
  // n >= 1 + 2 min H2 over those cells.
  double odd = kInf;
  if (swingByStep) {
    odd = 2 * toSteps(hopsTwo(swing.xy())) - 1;
  } else {
    const int ax = a % nx_, ay = a / nx_;
    const float za = z_[static_cast<std::size_t>(a)];
    std::int32_t best = kUnreachable;
    for (const Offset& o : moves1_) {
      const int bx = ax + o.dx, by = ay + o.dy;
      if (bx < 0 || by < 0 || bx >= nx_ || by >= ny_) continue;
      const auto b = static_cast<std::size_t>(bx + nx_ * by);
      if (std::isnan(z_[b])) continue;
      const double dz = static_cast<double>(z_[b]) - static_cast<double>(za);
      if (!std::isnan(za) && (dz < dzLo1_ || dz > dzHi1_)) continue;
      best = std::min(best, h2_[b]);
    }
    odd = 1 + 2 * toSteps(best);
  }
  return std::max(one, std::min(even, odd));
}

}  // namespace wos::planning
