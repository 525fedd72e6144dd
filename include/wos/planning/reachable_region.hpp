#pragma once
/// @file reachable_region.hpp
/// The cells a foot's centre can possibly reach from the initial stance on a fully known map: a
/// sound over-approximation of the set of support-foot positions any tree of Algorithm 1 can
/// hold (every footstep the planner can create lies in a cell of the region; the converse is not
/// claimed). Used to draw p_rand only where the tree can grow (`sample_reachable`) and to report
/// an unreachable goal at once instead of after the whole budget. docs/planner.md gives the proof.
///
/// The construction (all of it conservative; docs/planner.md, "Reachable region"):
/// - a cell is *standable* if it is ground and every cell whose centre lies within
///   w/2 - r/sqrt2 of its centre (w the enlarged sole's width, r the resolution) is ground within
///   height_tolerance of it: those cells overlap the sole's inscribed disc wherever the sole's
///   centre lies in the cell, so R1 needs them at the sole's height;
/// - standable cells joined through their 8 neighbours at the same height form *components*;
/// - a foot moves from f^j to f^(j+2) by at most twice the reach of R2 (Eq. 1) in the plane and
///   by |dz| <= 2 max(Delta_z^-, Delta_z^+) (Eq. 2 twice, through the other foot); its centre
///   moves along a straight line (SwingTrajectory) with the sole never higher than
///   max(z^a, z^b) + h_max, so it cannot pass over a cell all of whose points lie within w/2 of a
///   taller cell (R3 (i));
/// - a component is reached if a start foot stands in it, or a breadth-first *flight* from the
///   boundary of a reached component over passable cells meets it within the moves such a step
///   can take.

#include <cstdint>
#include <vector>

#include "wos/core/types.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::planning {

/// The reachable foot-centre cells of one map from one initial stance.
class ReachableRegion {
 public:
  /// An empty region (valid() false: nothing is known, every point "may" be reachable).
  ReachableRegion() = default;
  /// Computes the region of `checker`'s map (unknown cells block, as off-line) from both feet of
  /// `start`; O(cells + boundary cells x boundary cells within a step's reach).
  ReachableRegion(const FeasibilityChecker& checker, const Stance& start);

  /// True if the region was computed (both start feet stand on standable cells).
  bool valid() const { return valid_; }
  /// True if a foot centre at p may be reachable (always true if !valid()).
  bool mayReach(const Vec2& p) const;
  /// True if a foot centre in G may be reachable: a reachable cell overlaps the disc G.
  bool mayReach(const GoalRegion& g) const;
  /// The reachable cells' indices (ix + nx iy), increasing.
  const std::vector<std::int32_t>& cells() const { return cells_; }
  /// The reachable cells whose centres lie in `b`, increasing (for sampling in a window).
  std::vector<std::int32_t> cellsIn(const Bounds& b) const;
  /// The minimum corner of cell `index` [m].
  Vec2 cellCorner(std::int32_t index) const;
  /// Cell side [m].
  double resolution() const { return res_; }
  /// Number of components of standable cells.
  std::size_t componentCount() const { return components_; }
  /// Number of them reached from the start.
  std::size_t reachedComponentCount() const { return reachedComponents_; }
  /// Wall time of the construction [s].
  double seconds() const { return seconds_; }

 private:
  bool valid_ = false;
  int nx_ = 0, ny_ = 0;
  double res_ = 0.02;
  Vec2 origin_ = Vec2::Zero();
  std::vector<std::uint8_t> reachable_;  // per cell (ix + nx iy): 1 if reachable
  std::vector<std::int32_t> cells_;      // indices of the reachable cells
  std::size_t components_ = 0;
  std::size_t reachedComponents_ = 0;
  double seconds_ = 0.0;
};

}  // namespace wos::planning
