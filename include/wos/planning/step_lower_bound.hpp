#pragma once
/// @file step_lower_bound.hpp
/// A lower bound on the number of steps from a stance to the goal region G (the steps criterion
/// c_1 of Sec. 3.2.2), from two breadth-first searches over the map's cells, backwards from G:
/// H1(c), the fewest moves of at most D1 (the longest step) from cell c to G, and H2(c), the
/// fewest moves of at most D2 (the longest displacement of one foot over two steps, f^j to
/// f^(j+2)) from c to G, both through cells where a foot may stand, with the height limits of
/// R2 (Eq. 2) on every move. Used as the admissible and consistent heuristic of the A* planner
/// (`astar_heuristic=1`) and, with the reach of R2 instead of the catalogue U, as a certified
/// lower bound on the steps of any plan (docs/planner.md, "A lower bound on the steps" gives the
/// proof).

#include <cstdint>
#include <limits>
#include <vector>

#include "wos/core/types.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/planning/reachable_region.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::planning {

/// How far a foot can move in one step and in two steps, for one step model.
struct StepReach {
  /// D1: the largest planar distance between a support footstep f^j and the next one f^(j+1) [m].
  double one = 0.0;
  /// D2: the largest planar distance between f^j and f^(j+2) (the same foot) [m].
  double two = 0.0;
  /// The reach of the catalogue U (a plan made only of U's primitives: the A*'s): the exact
  /// maxima over the primitives of both subsets (plus 1e-9 m for rounding).
  static StepReach ofCatalogue(const PrimitiveCatalogue& u);
  /// The reach of R2 (Eqs. 1 and 3): any landing in R2's box with any yaw change in its limits,
  /// the RRT*'s steps included (ChooseParent and ReWire join footsteps no primitive joins); an
  /// upper bound of the true maxima (a fine grid over the yaw change, plus the grid's worst error).
  static StepReach ofKinematics(const KinematicLimits& k);
};

/// H1 and H2 on one map, one goal region and one step model; read-only once built.
class StepLowerBound {
 public:
  /// Sentinel of a cell from which G cannot be reached (or which no foot can stand on).
  static constexpr std::int32_t kUnreachable = std::numeric_limits<std::int32_t>::max();

  /// An empty bound (valid() false: steps() is 0 everywhere).
  StepLowerBound() = default;
  /// Builds H1 and H2 over the cells a foot may stand on: those of `region` if it is valid, else
  /// every ground cell of `checker`'s map; heights as in R1 (the cell under the foot's centre),
  /// R2's dz limits from `checker`'s parameters. O(cells x cells within D2).
  StepLowerBound(const FeasibilityChecker& checker, const ReachableRegion& region,
                 const GoalRegion& goal, const StepReach& reach);

  /// True if built.
  bool valid() const { return !h1_.empty(); }
  /// A lower bound on the number of steps from the stance (swing, support) until a support foot
  /// lies in G (0 if `support` lies in G; +inf if no plan exists). `swingByStep`: the stance's
  /// swing foot was the support foot one step before (true for every stance a plan reaches; false
  /// for an initial stance, whose feet may be any distance apart).
  double steps(const Footstep& swing, const Footstep& support, bool swingByStep) const;
  /// H1 at p: the least over the cells within 2e-6 m of p (kUnreachable outside the map or the
  /// standable cells).
  std::int32_t hopsOne(const Vec2& p) const { return at(h1_, p); }
  /// H2 at p, as hopsOne.
  std::int32_t hopsTwo(const Vec2& p) const { return at(h2_, p); }
  /// The reach the bound was built with.
  const StepReach& reach() const { return reach_; }
  /// Wall time of the construction [s].
  double seconds() const { return seconds_; }

 private:
  struct Offset {
    int dx, dy;
  };
  std::int32_t at(const std::vector<std::int32_t>& h, const Vec2& p) const;
  std::int32_t cellOf(const Vec2& p) const;  // -1 outside the map
  // Backward BFS from the goal cells over moves of at most `reach` [m] whose height change
  // z(to) - z(from) lies in [dzLo, dzHi] [m].
  std::vector<std::int32_t> search(const std::vector<Offset>& moves, double dzLo,
                                   double dzHi) const;

  int nx_ = 0, ny_ = 0;
  double res_ = 0.02;
  Vec2 origin_ = Vec2::Zero();
  StepReach reach_;
  GoalRegion goalRegion_;
  double dzLo1_ = 0.0, dzHi1_ = 0.0;  // one step's height change limits, with slack [m]
  std::vector<float> z_;              // height of each standable cell (NaN: not standable)
  std::vector<std::int32_t> goal_;    // standable cells meeting G
  std::vector<Offset> moves1_;        // cell offsets within D1 (square to square)
  std::vector<std::int32_t> h1_, h2_;
  double seconds_ = 0.0;
};

}  // namespace wos::planning
