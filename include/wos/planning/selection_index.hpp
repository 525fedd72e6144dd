#pragma once
/// @file selection_index.hpp
/// The exact nearest-vertex index of the selection step (Sec. 3.2.3): among indexed points
/// (m_x, m_y, psi_v) -- a stance's midpoint m_xy(v) [m] and sagittal yaw [rad] -- the one that
/// minimises the vertex-to-point metric
///   mu(v, p) = ||m_xy(v) - p|| + k_mu |psi(v, p)|,  psi = angle from the sagittal axis to p - m.
///
/// A k-d tree over (x, y, yaw) whose nodes store the bounding box of their points in all three
/// coordinates. For a node with xy-box Q (centre c, half-diagonal r) and yaw interval [a0, a1]
/// (mid-axis e, half-width w2), every point q of the node has ||q - p|| >= d(p, Q) and, by the
/// triangle inequality on the circle, psi(q, p) >= angle(p - c, e) - w1 - w2 where
/// w1 = asin(r / ||p - c||) <= r / sqrt(||p - c||^2 - r^2) bounds the angle under which the disc
/// around Q is seen from p. So LB = d(p, Q) + k_mu max(0, angle(p - c, e) - w1 - w2) is a lower
/// bound of mu over the node, and the branch-and-bound search (prune when LB >= the best mu
/// found) is exact.
/// This bound is much tighter than the Euclidean one of a plain k-d tree: with k_mu = 1 m/rad
/// the angular term is up to pi m, and it prunes every node whose vertices face away from p.
///
/// Best-first over the nodes of every tree at once (a min-heap by bound, descending into the
/// child of lower bound while it stays the most promising). Leaves hold up to 24 points; the
/// angular part of the bound uses the disc enclosing the box and a polynomial arctangent minus its
/// error bound (both keep it a lower bound), so a node costs no libm call.
///
/// Dynamic by the logarithmic method (Bentley-Saxe): a small buffer scanned linearly plus static
/// trees of capacities B 2^i; a full buffer is merged with the occupied levels below the first
/// free one, like a binary counter, so insertion costs O(log^2 n) amortised and a query visits
/// O(log n) trees. Removal is lazy (a flag per slot); merges drop removed points.
/// validate() checks every invariant (boxes contain their points, children inside parents, every
/// live slot present once, level sizes within capacity).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wos/core/types.hpp"

namespace wos::planning {

/// Exact nearest neighbour under mu over points (x, y, yaw) identified by non-negative slots.
class SelectionIndex {
 public:
  /// An empty index; kMu: the angular weight k_mu of mu [m/rad] (>= 0).
  explicit SelectionIndex(double kMu = 1.0);

  /// Adds the point of `slot` (slots are small non-negative integers, each added at most once
  /// until clear()): midpoint (x, y) [m], sagittal yaw [rad].
  void insert(std::int32_t slot, double x, double y, double yaw);
  /// Removes the point of `slot` (lazy: it is skipped by searches and dropped by merges).
  void remove(std::int32_t slot);
  /// Removes everything.
  void clear();
  /// The slot minimising mu to p and that minimum (kNoSlot / +inf if empty). Exact. Uses
  /// per-index scratch: one query at a time per index (as a planner's iterations are).
  std::int32_t nearest(const Vec2& p, double* muOut = nullptr) const;
  /// mu from the point (x, y, yaw) to p [m] (the formula the search evaluates).
  double mu(double x, double y, double yaw, const Vec2& p) const;
  /// Number of live points.
  std::size_t size() const { return live_; }
  /// Memory in use [B].
  std::size_t bytes() const;
  /// "" if every invariant holds, else the first violation.
  std::string validate() const;

  /// No slot.
  static constexpr std::int32_t kNoSlot = -1;

 private:
  struct Point {
    double x, y, yaw;
    double cosYaw, sinYaw;  // the sagittal axis as a unit vector
    std::int32_t slot;
  };
  struct Node {
    double x0, x1, y0, y1, a0, a1;  // bounding box [m], yaw interval [rad]
    double cx, cy, radius;          // centre and half-diagonal of the xy box [m]
    double axisX, axisY, halfArc;   // mid-yaw of [a0, a1] as a unit vector, half its width [rad]
    std::int32_t begin, end;        // points [begin, end) of the level
    std::int32_t left, right;       // children (-1 at a leaf)
  };
  struct Level {
    std::vector<Point> points;
    std::vector<Node> nodes;  // nodes[0] is the root when points is non-empty
  };

  std::int32_t build(Level& l, std::int32_t begin, std::int32_t end);
  void flushBuffer();
  /// A lower bound of mu over n's points, or +inf when no point of n can be below `best` [m].
  double lowerBound(const Node& n, const Vec2& p, double best) const;
  /// mu of q, or a value >= best (possibly +inf) when q cannot be below `best` [m].
  double pointMu(const Point& q, const Vec2& p, double best) const;
  bool alive(std::int32_t slot) const {
    return static_cast<std::size_t>(slot) < alive_.size() &&
           alive_[static_cast<std::size_t>(slot)] == kLive;
  }
  static constexpr std::uint8_t kLive = 1, kRemoved = 2;  // 0: never inserted

  double kMu_;
  std::vector<Point> buffer_;
  std::vector<Level> levels_;        // levels_[i]: empty or at most kBuffer 2^i points
  std::vector<std::uint8_t> alive_;  // per slot: 0 unused, kLive, kRemoved
  std::size_t live_ = 0;
  struct StackEntry {
    double lb;  // lower bound of mu over the node [m]
    std::int32_t level, node;
  };
  mutable std::vector<StackEntry> stack_;  // scratch heap of nearest(): one query at a time
};

}  // namespace wos::planning
