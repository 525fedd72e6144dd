#pragma once
/// @file feasibility.hpp
/// Footstep feasibility (Sec. 3.2.1): R1 (the footprint on one horizontal patch), R2 (kinematic
/// admissibility, Eqs. 1-3), R3 (the swing trajectory engine of Procedure 2 and the body volume
/// B), plus the clearance sigma and the edge costs of Sec. 3.2.2 (Eqs. 5-7).
///
/// The checks are exact on the map's cells and fast: per-map precomputation (a flatness distance
/// map and square max-filters of the heights) decides most queries in O(1) with provable bounds;
/// only the undecided ones iterate over cells. docs/planner.md gives the proofs.

#include <memory>
#include <optional>
#include <vector>

#include "wos/core/swing_trajectory.hpp"
#include "wos/planning/planner_parameters.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos::planning {

/// Read-only, thread-safe feasibility checks on one map with one parameter set.
class FeasibilityChecker {
 public:
  /// Precomputes the per-map data (flatness distance, clearance, max-filters); O(cells).
  FeasibilityChecker(std::shared_ptr<const ElevationMap> map, const PlannerParameters& params,
                     const FootGeometry& foot);

  /// R1: the height of a footstep at (xy, yaw) if every cell overlapping the (enlarged) footprint
  /// is ground at one height (within height_tolerance) [m]; nullopt otherwise.
  std::optional<double> footstepHeight(const Vec2& xy, double yaw) const;
  /// R2 (Eqs. 1-3): `next` (f^j) is kinematically admissible from `previous` (f^(j-1)).
  bool kinematicallyAdmissible(const Footstep& next, const Footstep& previous) const;
  /// R3 (i), Procedure 2: the smallest apex height h in {h_min, h_min + dh, ..., <= h_max} for
  /// which the (enlarged) sole sweeping along DeformTrajectory(from, to, h) stays above every cell
  /// [m]; nullopt if none.
  std::optional<double> swingApex(const Footstep& from, const Footstep& to) const;
  /// R3 (ii): the body cylinder B of the stance (a, b) is collision-free: every cell overlapping
  /// the disc of radius r_b about the midpoint is lower than z_m + z_b.
  bool bodyCollisionFree(const Footstep& a, const Footstep& b) const;
  /// The swing trajectory phi from `from` to `to` with apex `h` and the parameters' timing.
  SwingTrajectory trajectory(const Footstep& from, const Footstep& to, double h) const;

  /// sigma(f): clearance at the representative point [m] (Sec. 3.2.2; 0 off the map).
  double clearance(const Vec2& p) const;
  /// The edge cost l(v^a, v^b) = w1 l_1 + w2 l_2 + w3 l_3 (Eqs. 5-7) of the step moving the swing
  /// foot of v^a (`swingFrom`) to the support foot of v^b (`landing`).
  double edgeCost(const Footstep& swingFrom, const Footstep& landing) const;

  /// The (enlarged) footprint rectangle used by R1 and R3 at (xy, yaw), grown by `extra` per side.
  OrientedRect footprint(const Vec2& xy, double yaw, double extra = 0.0) const;
  /// The map checked against.
  const ElevationMap& map() const { return *map_; }
  /// Shared ownership of the map.
  const std::shared_ptr<const ElevationMap>& mapPtr() const { return map_; }
  /// The parameters the checks use.
  const PlannerParameters& parameters() const { return params_; }
  /// The sole.
  const FootGeometry& foot() const { return foot_; }
  /// Seconds spent precomputing.
  double precomputeSeconds() const { return precomputeSeconds_; }

 private:
  float cellZ(int ix, int iy) const {
    return (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) ? z_[ix + nx_ * iy]
                                                        : ElevationMap::kUnknown;
  }
  float gridAt(const std::vector<float>& g, int ix, int iy, float outside) const {
    return (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) ? g[ix + nx_ * iy] : outside;
  }
  /// Highest cell overlapping the rectangle (+inf if any is unknown), stopping as soon as it
  /// exceeds `stopAbove`.
  double maxHeightIn(const OrientedRect& r, double stopAbove) const;

  std::shared_ptr<const ElevationMap> map_;
  PlannerParameters params_;
  FootGeometry foot_;
  double res_ = 0.02;
  Vec2 origin_ = Vec2::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<float> z_;             // elevation, ix + nx * iy
  std::vector<float> flatDistance_;  // distance to the nearest cell at another height [m]
  std::vector<float> clearance_;     // sigma [m]
  std::vector<float> maxFoot_;       // max height over a square of half-width footHalf_ cells
  std::vector<float> maxBody_;       // max height over a square of half-width bodyHalf_ cells
  int footHalf_ = 0, bodyHalf_ = 0;
  double footLength_ = 0, footWidth_ = 0;  // enlarged sole [m]
  double footCircumradius_ = 0;            // of the enlarged sole [m]
  double precomputeSeconds_ = 0;
};

}  // namespace wos::planning
