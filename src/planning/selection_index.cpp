#include "wos/planning/selection_index.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wos/core/angles.hpp"

namespace wos::planning {
namespace {

constexpr std::size_t kBuffer = 128;  // points scanned linearly before they go into a tree
constexpr std::int32_t kLeaf = 24;    // points per leaf
constexpr double kInf = std::numeric_limits<double>::infinity();
// A bound is compared with the best mu found with this slack, so rounding cannot prune the
// winner [m].
constexpr double kBoundSlack = 1e-12;

// A lower bound of the angle between (a, b) and the x axis for c = |cross| >= 0 and any dot d,
// in [0, pi] [rad]: the polynomial of Abramowitz & Stegun 4.4.49 (|error| <= 1e-5 on [0, 1])
// minus twice its error bound. Cheap enough for every node the search touches.
double angleLowerBound(double c, double d) {
  const double ad = std::abs(d);
  const double big = std::max(c, ad), small = std::min(c, ad);
  if (big == 0.0) return 0.0;
  const double x = small / big, x2 = x * x;
  double a =
      x * (0.9998660 + x2 * (-0.3302995 + x2 * (0.1801410 + x2 * (-0.0851330 + x2 * 0.0208351))));
  if (c > ad) a = 0.5 * kPi - a;
  if (d < 0) a = kPi - a;
  return a - 2e-5;
}

}  // namespace

SelectionIndex::SelectionIndex(double kMu) : kMu_(kMu) {
  if (!(kMu >= 0)) throw std::invalid_argument("SelectionIndex: k_mu must be >= 0");
}

double SelectionIndex::mu(double x, double y, double yaw, const Vec2& p) const {
  const double dx = p.x() - x, dy = p.y() - y;
  const double d = std::hypot(dx, dy);
  const double psi = d > 0 ? std::abs(angleDiff(std::atan2(dy, dx), yaw)) : 0.0;
  return d + kMu_ * psi;
}

void SelectionIndex::insert(std::int32_t slot, double x, double y, double yaw) {
  if (slot < 0) throw std::invalid_argument("SelectionIndex: negative slot");
  const auto s = static_cast<std::size_t>(slot);
  if (s >= alive_.size()) alive_.resize(std::max(s + 1, 2 * alive_.size()), 0);
  if (alive_[s] != 0) throw std::logic_error("SelectionIndex: slot inserted twice");
  alive_[s] = kLive;
  ++live_;
  const double a = wrapAngle(yaw);
  buffer_.push_back({x, y, a, std::cos(a), std::sin(a), slot});
  if (buffer_.size() >= kBuffer) flushBuffer();
}

void SelectionIndex::remove(std::int32_t slot) {
  if (!alive(slot)) throw std::logic_error("SelectionIndex: removing a slot that is not live");
  alive_[static_cast<std::size_t>(slot)] = kRemoved;
  --live_;
}

void SelectionIndex::clear() {
  buffer_.clear();
  levels_.clear();
  alive_.clear();
  live_ = 0;
}

void SelectionIndex::flushBuffer() {
  // Binary counter: the carry (live buffer points) absorbs every occupied level until a free
  // level with room for it is found.
  std::vector<Point> carry;
  carry.reserve(buffer_.size());
  for (const Point& q : buffer_)
    if (alive(q.slot)) carry.push_back(q);
  buffer_.clear();
  std::size_t i = 0;
  for (;; ++i) {
    if (i == levels_.size()) levels_.emplace_back();
    Level& l = levels_[i];
    for (const Point& q : l.points)
      if (alive(q.slot)) carry.push_back(q);
    l.points.clear();
    l.nodes.clear();
    if (carry.size() <= (kBuffer << i)) break;
  }
  // Levels below i are now empty; level i takes the carry.
  Level& l = levels_[i];
  l.points = std::move(carry);
  l.points.shrink_to_fit();
  if (!l.points.empty()) {
    l.nodes.reserve(2 * l.points.size() / kLeaf + 1);
    build(l, 0, static_cast<std::int32_t>(l.points.size()));
  }
  l.nodes.shrink_to_fit();
}

std::int32_t SelectionIndex::build(Level& l, std::int32_t begin, std::int32_t end) {
  Node n{kInf, -kInf, kInf, -kInf, kInf, -kInf, 0, 0, 0, 0, 0, 0, begin, end, -1, -1};
  for (std::int32_t i = begin; i < end; ++i) {
    const Point& q = l.points[static_cast<std::size_t>(i)];
    n.x0 = std::min(n.x0, q.x), n.x1 = std::max(n.x1, q.x);
    n.y0 = std::min(n.y0, q.y), n.y1 = std::max(n.y1, q.y);
    n.a0 = std::min(n.a0, q.yaw), n.a1 = std::max(n.a1, q.yaw);
  }
  n.cx = 0.5 * (n.x0 + n.x1), n.cy = 0.5 * (n.y0 + n.y1);
  n.radius = 0.5 * std::hypot(n.x1 - n.x0, n.y1 - n.y0);
  const double mid = 0.5 * (n.a0 + n.a1);
  n.axisX = std::cos(mid), n.axisY = std::sin(mid), n.halfArc = 0.5 * (n.a1 - n.a0);
  const auto id = static_cast<std::int32_t>(l.nodes.size());
  l.nodes.push_back(n);
  if (end - begin <= kLeaf) return id;
  // Split at the median of the widest coordinate (yaw weighted by k_mu, its scale in mu).
  const std::array<double, 3> ext = {n.x1 - n.x0, n.y1 - n.y0, kMu_ * (n.a1 - n.a0)};
  const int dim = static_cast<int>(std::max_element(ext.begin(), ext.end()) - ext.begin());
  const auto key = [dim](const Point& q) { return dim == 0 ? q.x : dim == 1 ? q.y : q.yaw; };
  const std::int32_t half = begin + (end - begin) / 2;
  std::nth_element(l.points.begin() + begin, l.points.begin() + half, l.points.begin() + end,
                   [&](const Point& a, const Point& b) { return key(a) < key(b); });
  const std::int32_t left = build(l, begin, half);
  const std::int32_t right = build(l, half, end);
  l.nodes[static_cast<std::size_t>(id)].left = left;
  l.nodes[static_cast<std::size_t>(id)].right = right;
  return id;
}

double SelectionIndex::pointMu(const Point& q, const Vec2& p, double best) const {
  // psi = angle between the sagittal axis and p - m, in [0, pi], without wrapping.
  const double dx = p.x() - q.x, dy = p.y() - q.y;
  const double d2 = dx * dx + dy * dy;
  if (d2 >= best * best) return kInf;  // mu >= d >= best cannot win (best >= 0)
  const double d = std::sqrt(d2);
  if (d == 0.0 || kMu_ == 0.0 || d >= best) return d;  // d >= best: mu >= d cannot win
  const double c = std::abs(q.cosYaw * dy - q.sinYaw * dx), dot = q.cosYaw * dx + q.sinYaw * dy;
  const double lb = d + kMu_ * angleLowerBound(c, dot);
  if (lb >= best) return lb;  // cannot win either: skip the exact arctangent
  return d + kMu_ * std::atan2(c, dot);
}

double SelectionIndex::lowerBound(const Node& n, const Vec2& p, double best) const {
  const double ex = std::max({n.x0 - p.x(), 0.0, p.x() - n.x1});
  const double ey = std::max({n.y0 - p.y(), 0.0, p.y() - n.y1});
  const double e2 = ex * ex + ey * ey;
  if (e2 >= best * best) return kInf;  // every point is at least best away: nothing can win
  const double d = std::sqrt(e2);
  // Already pruned by distance, or p too close to the box for a useful angular bound.
  if (d >= best || kMu_ == 0.0) return d;
  const double vx = p.x() - n.cx, vy = p.y() - n.cy;
  const double dc2 = vx * vx + vy * vy, r2 = n.radius * n.radius;
  if (dc2 <= r2 * (1 + 1e-9) + 1e-18) return d;
  // Every direction p - q, q in the box, lies within w1 = asin(r / dc) of p - c (the box is in
  // the disc of radius r about c); tan(w1) = r / sqrt(dc^2 - r^2) >= w1 bounds it from above.
  const double w1 = n.radius / std::sqrt(dc2 - r2);
  // Every sagittal axis of the node lies within halfArc of the node's mid-yaw axis.
  const double between =
      angleLowerBound(std::abs(n.axisX * vy - n.axisY * vx), n.axisX * vx + n.axisY * vy);
  const double gap = between - w1 - n.halfArc;
  return gap > 0 ? d + kMu_ * gap : d;
}

std::int32_t SelectionIndex::nearest(const Vec2& p, double* muOut) const {
  double best = kInf;
  std::int32_t bestSlot = kNoSlot;
  const auto visit = [&](const Point& q) {
    if (!alive(q.slot)) return;
    const double m = pointMu(q, p, best);
    if (m < best) best = m, bestSlot = q.slot;
  };
  // Best-first branch and bound over the nodes of every level at once: a min-heap of nodes by
  // lower bound; the search ends when the smallest bound left is not below the best mu found.
  // From a popped node the search descends into the child of lower bound while that child is
  // still the most promising node (the other child goes to the heap).
  std::vector<StackEntry>& heap = stack_;
  const auto worse = [](const StackEntry& a, const StackEntry& b) { return a.lb > b.lb; };
  heap.clear();
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const Level& l = levels_[i];
    if (l.points.empty()) continue;
    const double lb = lowerBound(l.nodes[0], p, best);
    if (lb < best + kBoundSlack) heap.push_back({lb, static_cast<std::int32_t>(i), 0});
  }
  std::make_heap(heap.begin(), heap.end(), worse);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), worse);
    StackEntry e = heap.back();
    heap.pop_back();
    if (e.lb >= best + kBoundSlack) break;  // every node left has a bound at least this
    const Level& l = levels_[static_cast<std::size_t>(e.level)];
    while (true) {
      const Node& n = l.nodes[static_cast<std::size_t>(e.node)];
      if (n.left < 0) {
        for (std::int32_t k = n.begin; k < n.end; ++k) visit(l.points[static_cast<std::size_t>(k)]);
        break;
      }
      const double bl = lowerBound(l.nodes[static_cast<std::size_t>(n.left)], p, best);
      const double br = lowerBound(l.nodes[static_cast<std::size_t>(n.right)], p, best);
      const StackEntry left{bl, e.level, n.left}, right{br, e.level, n.right};
      const StackEntry& nearChild = bl <= br ? left : right;
      const StackEntry& farChild = bl <= br ? right : left;
      if (farChild.lb < best + kBoundSlack) {
        heap.push_back(farChild);
        std::push_heap(heap.begin(), heap.end(), worse);
      }
      if (!(nearChild.lb < best + kBoundSlack)) break;
      if (!heap.empty() && heap.front().lb < nearChild.lb) {
        heap.push_back(nearChild);
        std::push_heap(heap.begin(), heap.end(), worse);
        break;
      }
      e = nearChild;
    }
  }
  // The buffer last: with the trees' best most of its points are rejected by distance alone.
  for (const Point& q : buffer_) visit(q);
  if (muOut) *muOut = best;
  return bestSlot;
}

std::size_t SelectionIndex::bytes() const {
  std::size_t b = buffer_.capacity() * sizeof(Point) + alive_.capacity();
  for (const Level& l : levels_)
    b += l.points.capacity() * sizeof(Point) + l.nodes.capacity() * sizeof(Node);
  return b + levels_.capacity() * sizeof(Level);
}

std::string SelectionIndex::validate() const {
  std::vector<int> seen(alive_.size(), 0);
  std::size_t liveFound = 0;
  const auto count = [&](const Point& q) -> std::string {
    if (q.slot < 0 || static_cast<std::size_t>(q.slot) >= alive_.size())
      return "point with an unknown slot";
    if (++seen[static_cast<std::size_t>(q.slot)] > 1) return "slot stored twice";
    if (!(q.yaw >= -kPi && q.yaw <= kPi)) return "yaw outside [-pi, pi]";
    liveFound += alive(q.slot);
    return {};
  };
  if (buffer_.size() >= kBuffer) return "buffer over capacity";
  for (const Point& q : buffer_)
    if (auto e = count(q); !e.empty()) return "buffer: " + e;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const Level& l = levels_[i];
    const std::string at = "level " + std::to_string(i) + ": ";
    if (l.points.size() > (kBuffer << i)) return at + "over capacity";
    if (l.points.empty() != l.nodes.empty()) return at + "points without nodes or vice versa";
    for (const Point& q : l.points)
      if (auto e = count(q); !e.empty()) return at + e;
    std::size_t leafPoints = 0;
    for (const Node& n : l.nodes) {
      if (n.begin < 0 || n.end > static_cast<std::int32_t>(l.points.size()) || n.begin >= n.end)
        return at + "node range out of bounds";
      for (std::int32_t k = n.begin; k < n.end; ++k) {
        const Point& q = l.points[static_cast<std::size_t>(k)];
        if (q.x < n.x0 || q.x > n.x1 || q.y < n.y0 || q.y > n.y1 || q.yaw < n.a0 || q.yaw > n.a1)
          return at + "a point lies outside its node's box";
      }
      if (n.left < 0) {
        if (n.right >= 0) return at + "half leaf";
        if (n.end - n.begin > kLeaf) return at + "leaf over capacity";
        leafPoints += static_cast<std::size_t>(n.end - n.begin);
        continue;
      }
      const Node& a = l.nodes[static_cast<std::size_t>(n.left)];
      const Node& b = l.nodes[static_cast<std::size_t>(n.right)];
      if (a.begin != n.begin || a.end != b.begin || b.end != n.end)
        return at + "children do not partition their parent";
    }
    if (leafPoints != l.points.size()) return at + "leaves do not cover the points";
  }
  std::size_t flagged = 0;
  for (std::size_t s = 0; s < alive_.size(); ++s) {
    flagged += alive_[s] == kLive;
    if (alive_[s] == kLive && seen[s] != 1) return "live slot " + std::to_string(s) + " not stored";
  }
  if (flagged != live_ || liveFound != live_) return "live count differs";
  return {};
}

}  // namespace wos::planning
