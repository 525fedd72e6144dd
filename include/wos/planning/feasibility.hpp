#pragma once
/// @file feasibility.hpp
/// Footstep feasibility (Sec. 3.2.1): R1 (the footprint on one horizontal patch), R2 (kinematic
/// admissibility, Eqs. 1-3), R3 (the swing trajectory engine of Procedure 2 and the body volume
/// B), plus the clearance sigma and the edge costs of Sec. 3.2.2 (Eqs. 5-7).
///
/// The checks are exact on the map's cells and fast: per-map precomputation (a flatness distance
/// map and square max-filters of the heights) decides most queries in O(1) with provable bounds;
/// only the undecided ones iterate over cells. docs/planner.md gives the proofs.

#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "wos/core/swing_trajectory.hpp"
#include "wos/planning/planner_parameters.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos::planning {

/// How R3 (swing trajectory, body volume B) treats unknown cells of the map.
enum class UnknownCells {
  Blocking,  ///< off-line (Sec. 3.2.1): an unknown cell is an obstacle of infinite height
  /// on-line (Sec. 4.3): the space above an unobserved cell is conjectured free (a landing that
  /// passes the n-bar rule has unknown cells under the sole at touchdown); UpdateTree re-checks
  /// the step once the cells are observed. Outside the map stays blocking.
  Ignored,
};

/// The cells of M_z under a footprint (DetermineFootstepHeight of Sec. 4.3).
struct FootprintSurvey {
  int known = 0;      ///< n_k: cells with a known height
  int unknown = 0;    ///< n_u: unknown cells (NaN, or outside the map)
  int holes = 0;      ///< cells with no ground (-inf): never stepped on
  double mean = 0.0;  ///< mean of the n_k known heights [m] (0 if n_k = 0)
  double minZ = 0.0;  ///< lowest known height [m]
  double maxZ = 0.0;  ///< highest known height [m]
};

/// The n-bar and z-bar rules of Sec. 4.3 (the on-line R1).
struct SensedHeightRule {
  double knownFraction = 0.9;     ///< n-bar: z is known if n_k / (n_k + n_u) > this
  double heightTolerance = 0.02;  ///< z-bar: R1 holds if |z_k - z_sup| <= this for every z_k [m]
};

/// The on-line height of a footstep and its R1 verdict (Sec. 4.3).
struct SensedHeight {
  bool feasible = false;  ///< R1 holds (z-bar rule, no hole under the sole)
  bool known = false;     ///< n_k / (n_k + n_u) > n-bar: z is the mean of the known heights
  double z = 0.0;         ///< the mean of the known heights, or the conjecture if unspecified [m]
};

/// DetermineFootstepHeight and the on-line R1 (Sec. 4.3) on a survey: z = mean of the known
/// heights if n_k / (n_k + n_u) > n-bar, else unspecified and conjectured to be `conjecturedZ`
/// (z of f_swg); R1 holds if no cell is a hole and every known z_k has |z_k - z| <= z-bar.
SensedHeight determineFootstepHeight(const FootprintSurvey& s, double conjecturedZ,
                                     const SensedHeightRule& rule);

/// Read-only, thread-safe feasibility checks on one map with one parameter set.
class FeasibilityChecker {
 public:
  /// Precomputes the per-map data (flatness distance, clearance, max-filters); O(cells).
  /// `unknown` says how R3 treats unknown cells (R1 always sees them as unknown);
  /// `supportTolerance` [m]: while the sole is over its own footprint (the vertical phases of the
  /// swing), R3 (i) ignores cells up to this above it (R1 took them as its ground: z-bar on-line).
  FeasibilityChecker(std::shared_ptr<const ElevationMap> map, const PlannerParameters& params,
                     const FootGeometry& foot, UnknownCells unknown = UnknownCells::Blocking,
                     double supportTolerance = 0.0);

  /// R1: the height of a footstep at (xy, yaw) if every cell overlapping the (enlarged) footprint
  /// is ground at one height (within height_tolerance) [m]; nullopt otherwise.
  std::optional<double> footstepHeight(const Vec2& xy, double yaw) const;
  /// Continuous foothold adjustment (PlannerParameters::adjustment; docs/planner.md, "Foothold
  /// adjustment"): for a footstep `nominal` that fails R1, the level z0 on which most of its
  /// (enlarged) footprint lies, and a pose within foothold_max_shift per axis and
  /// foothold_max_rotation of it, R2-admissible from `previous`, whose footprint passes R1 on z0,
  /// found by pushing the sole away from its cells off z0 (then from those within
  /// foothold_target_margin of it). The adjusted footstep (z = z0), or nullopt if there is no such
  /// level (under 60 % of the sole's cells on it, or a wall under it) or the wiggle finds no pose.
  std::optional<Footstep> adjustFoothold(const Footstep& nominal, const Footstep& previous) const;
  /// The same on a sensed map (Sec. 4.3's R1): a level is a cluster of known heights within
  /// z-bar, unknown cells are no edge (they push the sole only as the margin ring does), a cell
  /// is on z0 within z-bar / 2 of the level's mean, and the verdict is the on-line R1 (sensedHeight
  /// with `conjecturedZ` [m]) at a known height within z-bar / 2 of z0; the adjusted footstep has
  /// that height.
  std::optional<Footstep> adjustFoothold(const Footstep& nominal, const Footstep& previous,
                                         const SensedHeightRule& rule, double conjecturedZ) const;
  /// The cells under the (enlarged) footprint at (xy, yaw): n_k, n_u, holes, mean height.
  FootprintSurvey surveyFootprint(const Vec2& xy, double yaw) const;
  /// The cells under any rectangle `rect` (surveyFootprint without its fast path).
  FootprintSurvey surveyRect(const OrientedRect& rect) const;
  /// The on-line R1 (Sec. 4.3) of a footstep at (xy, yaw): surveyFootprint then
  /// determineFootstepHeight with the conjecture `conjecturedZ` [m].
  SensedHeight sensedHeight(const Vec2& xy, double yaw, double conjecturedZ,
                            const SensedHeightRule& rule) const {
    return determineFootstepHeight(surveyFootprint(xy, yaw), conjecturedZ, rule);
  }
  /// R2 (Eqs. 1-3): `next` (f^j) is kinematically admissible from `previous` (f^(j-1)).
  bool kinematicallyAdmissible(const Footstep& next, const Footstep& previous) const;
  /// R3 (i), Procedure 2: the smallest apex height h in {h_min, h_min + dh, ..., <= h_max} for
  /// which the (enlarged) sole sweeping along DeformTrajectory(from, to, h) stays above every cell
  /// [m]; nullopt if none.
  std::optional<double> swingApex(const Footstep& from, const Footstep& to) const;
  /// R3 (ii): the body cylinder B of the stance (a, b) is collision-free: every cell overlapping
  /// the disc of radius r_b about the midpoint is lower than z_m + z_b; with r_s > 0, also every
  /// cell within r_s of the landing b's centre is lower than b's height + z_s.
  bool bodyCollisionFree(const Footstep& a, const Footstep& b) const;
  /// The swing trajectory phi from `from` to `to` with apex `h` and the parameters' timing.
  SwingTrajectory trajectory(const Footstep& from, const Footstep& to, double h) const;

  /// sigma(f): clearance at the representative point [m] (Sec. 3.2.2; 0 off the map). The
  /// clearance map is computed at construction when the edge costs use l_3, else on the first
  /// call (thread-safe), so checkers whose edge costs do not use l_3 do not pay for it.
  double clearance(const Vec2& p) const;
  /// The edge cost l(v^a, v^b) = w1 l_1 + w2 l_2 + w3 l_3 (Eqs. 5-7) of the step moving the swing
  /// foot of v^a (`swingFrom`) to the support foot of v^b (`landing`).
  double edgeCost(const Footstep& swingFrom, const Footstep& landing) const;
  /// The foothold margin m(f) of a footstep on its level: the largest k r (k = 0, 1, ..., r the
  /// resolution, k r <= max_margin) for which the (enlarged) footprint grown by k r per side is
  /// still ground at f's height (within height_tolerance) [m]; 0 if R1 fails.
  double footholdMargin(const Footstep& f) const;
  /// The part of edgeCost() that depends on the landing only: w3 l_3 + w4 l_4 of `landing` (0 if
  /// w3 = w4 = 0).
  double landingTerm(const Footstep& landing) const;
  /// edgeCost(swingFrom, landing) given landingTerm(landing) (the same value, bit for bit).
  double edgeCost(const Footstep& swingFrom, const Footstep& landing, double landingTerm) const;

  /// A lower bound of edgeCost(swingFrom, landing, landingTerm) over every swingFrom: the cost
  /// without its height term (exact in floating point: the dropped term is non-negative).
  double edgeCostLowerBound(double landingTerm) const {
    return params_.weights.usesLandingTerm() ? params_.weights.steps + landingTerm
                                             : params_.weights.steps;
  }
  /// A lower bound of edgeCost() over every step of this map: w1 + w3 / max(max sigma,
  /// min_clearance) + w4 / max(max_margin, min_margin).
  double minEdgeCost() const { return edgeCostLowerBound(minLandingTerm_); }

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
  /// How R3 treats unknown cells.
  UnknownCells unknownCells() const { return unknown_; }
  /// Seconds spent precomputing.
  double precomputeSeconds() const { return precomputeSeconds_; }

 private:
  float cellZ(int ix, int iy) const {
    return (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) ? z_[ix + nx_ * iy]
                                                        : ElevationMap::kUnknown;
  }
  /// Height of a cell as an obstacle for R3 (unknown: +inf if blocking, -inf if ignored inside
  /// the map; NaN outside).
  float obstacleZ(int ix, int iy) const {
    return (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) ? obstacle_[ix + nx_ * iy]
                                                        : ElevationMap::kUnknown;
  }
  float gridAt(const std::vector<float>& g, int ix, int iy, float outside) const {
    return (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) ? g[ix + nx_ * iy] : outside;
  }
  /// The cells off level z0 about a footprint, for the foothold adjustment.
  struct OffLevel {
    int score = 0;       ///< 1024 per cell under the sole off z0 + 1 per cell of the margin ring
    double pushU = 0;    ///< weighted cells behind minus ahead (along the sole's length)
    double pushV = 0;    ///< weighted cells to the right minus to the left
    bool fixed = false;  ///< a cell under the sole farther inside than any shift can clear
  };
  /// Half-extents [m] of the (enlarged) sole at `yaw` grown by half a cell's extent on its axes:
  /// a cell whose centre lies strictly inside them overlaps the sole on the sole's own axes.
  Vec2 soleReach(double yaw) const {
    const double reach = 0.5 * res_ * (std::abs(std::cos(yaw)) + std::abs(std::sin(yaw)));
    return {0.5 * footLength_ + reach, 0.5 * footWidth_ + reach};
  }
  /// Calls f(ix, iy, u, v) for every cell whose centre (u, v) in the frame of the rectangle
  /// centred at `xy` with `yaw` lies strictly inside its half-extents `half` [m] (visited over
  /// the rectangle's bounding box); stops when f returns false.
  template <class F>
  void forEachCellCentreIn(const Vec2& xy, double yaw, const Vec2& half, F&& f) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double ex = std::abs(c) * half.x() + std::abs(s) * half.y();
    const double ey = std::abs(s) * half.x() + std::abs(c) * half.y();
    const int ix0 = static_cast<int>(std::floor((xy.x() - ex - origin_.x()) / res_));
    const int ix1 = static_cast<int>(std::floor((xy.x() + ex - origin_.x()) / res_));
    const int iy0 = static_cast<int>(std::floor((xy.y() - ey - origin_.y()) / res_));
    const int iy1 = static_cast<int>(std::floor((xy.y() + ey - origin_.y()) / res_));
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double dx = origin_.x() + (ix + 0.5) * res_ - xy.x();
      for (int iy = iy0; iy <= iy1; ++iy) {
        const double dy = origin_.y() + (iy + 0.5) * res_ - xy.y();
        const double u = c * dx + s * dy, v = -s * dx + c * dy;
        if (std::abs(u) >= half.x() || std::abs(v) >= half.y()) continue;
        if (!f(ix, iy, u, v)) return;
      }
    }
  }
  /// The adjustment's objective at (xy, yaw) on level z0 (cells under the footprint grown by
  /// foothold_target_margin); stops counting once the score reaches `stopAt`.
  /// How the adjustment tells a level: off-line, ground within height_tolerance (unknown cells
  /// off it); on a sensed map, known cells within z-bar / 2 of it (an unknown cell is off it, but
  /// pushes the sole only as a cell of the margin ring does).
  struct LevelRule {
    double tolerance = 0;         ///< a cell within this of z0 is on the level [m]
    double clusterTolerance = 0;  ///< heights within this of a level's first are one level [m]
    const SensedHeightRule* sensed = nullptr;  ///< the on-line R1 (nullptr: off-line R1)
    double conjecturedZ = 0;                   ///< z of f_swg, the on-line R1's conjecture [m]
    /// z (a cell's height) counts as on level z0.
    bool onLevel(float z, float z0) const {
      return ElevationMap::isGround(z) && std::abs(z - z0) <= tolerance;
    }
  };
  OffLevel offLevel(const Vec2& xy, double yaw, float z0, int stopAt, const LevelRule& rule) const;
  /// adjustFoothold under `rule`.
  std::optional<Footstep> adjustOnLevel(const Footstep& nominal, const Footstep& previous,
                                        const LevelRule& rule) const;
  /// Highest cell overlapping the rectangle (+inf if any is unknown), stopping as soon as it
  /// exceeds `stopAbove`.
  double maxHeightIn(const OrientedRect& r, double stopAbove) const;
  /// Highest obstacle cell of column ix over rows iy0..iy1 (inside the map, iy0 <= iy1; +inf if
  /// any is unknown).
  float columnMax(int ix, int iy0, int iy1) const;

  std::shared_ptr<const ElevationMap> map_;
  PlannerParameters params_;
  FootGeometry foot_;
  double res_ = 0.02;
  Vec2 origin_ = Vec2::Zero();
  int nx_ = 0, ny_ = 0;
  UnknownCells unknown_ = UnknownCells::Blocking;
  double supportTolerance_ = 0.0;          // R3 (i) slack over the sole's own footprint [m]
  std::vector<float> z_;                   // elevation, ix + nx * iy
  std::vector<float> obstacle_;            // z_ with unknown cells set to -inf if ignored (R3)
  std::vector<std::uint8_t> flatAround_;   // 1: footHalf_ square around the cell flat ground
  bool flatAt(const CellIndex& c) const {  // flatAround_ (false outside the map)
    return c.ix >= 0 && c.iy >= 0 && c.ix < nx_ && c.iy < ny_ &&
           flatAround_[static_cast<std::size_t>(c.ix + nx_ * c.iy)] != 0;
  }
  mutable std::once_flag clearanceOnce_;
  bool clearanceReady_ = false;           // clearance_ computed in the constructor
  mutable std::vector<float> clearance_;  // sigma [m], computed on first use
  std::vector<float> maxFoot_;            // max height over a square of half-width footHalf_ cells
  std::vector<float> maxBody_;            // max height over a square of half-width bodyHalf_ cells
  // colMax_[k][iy + ny * ix]: max of obstacle_ (NaN as +inf) over rows iy..iy + 2^k - 1 of
  // column ix (clipped at the map's edge).
  std::array<std::vector<float>, 4> colMax_;
  int footHalf_ = 0, bodyHalf_ = 0;
  double footLength_ = 0, footWidth_ = 0;  // enlarged sole [m]
  double footCircumradius_ = 0;            // of the enlarged sole [m]
  double precomputeSeconds_ = 0;
  double minLandingTerm_ = 0;  // w3 / max(max sigma, min_clearance): the least l_3 term [m]
};

}  // namespace wos::planning
