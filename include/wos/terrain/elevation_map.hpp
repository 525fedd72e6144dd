#pragma once
/// @file elevation_map.hpp
/// The 2.5D elevation map M_z of the paper (assumption A1): a grid of equal square cells, each
/// holding the height z = M_z(x, y) of the ground, in the spirit of grid_map: one geometry, any
/// number of named float layers ("elevation" always; "variance", "clearance", ... as needed).
///
/// Conventions (see docs/terrain.md):
/// - Cell (ix, iy) covers [x0 + ix r, x0 + (ix+1) r) x [y0 + iy r, y0 + (iy+1) r), with (x0, y0)
///   the map's minimum corner and r the resolution [m]; its centre is at +r/2 in both axes.
/// - Layers are Eigen matrices indexed (ix, iy): rows along x, columns along y.
/// - In the "elevation" layer a value is a height [m], kHole (-inf: no ground at all, an infinitely
///   deep hole) or kUnknown (NaN: never observed, the on-line case). Outside the map every cell
///   reads as unknown.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wos/core/types.hpp"

namespace wos {

/// Integer index of a cell; may lie outside the map (then it reads as unknown).
struct CellIndex {
  int ix = 0;  ///< column along x
  int iy = 0;  ///< row along y
  /// Equality of both components.
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

/// An axis-aligned rectangle of the plane [m].
struct Bounds {
  Vec2 min = Vec2::Zero();  ///< minimum corner [m]
  Vec2 max = Vec2::Zero();  ///< maximum corner [m]
  /// True if p lies inside (borders included).
  bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// A rotated rectangle of the plane: a footprint, or a patch seen from above.
struct OrientedRect {
  Vec2 center = Vec2::Zero();  ///< centre [m]
  double yaw = 0.0;            ///< orientation of the length axis [rad]
  double length = 0.0;         ///< extent along the yaw direction [m]
  double width = 0.0;          ///< extent across it [m]
  /// The four corners, counter-clockwise.
  std::array<Vec2, 4> corners() const;
  /// True if p lies inside or on the border.
  bool contains(const Vec2& p) const;
};

/// The 2.5D elevation map with named layers and region iterators.
class ElevationMap {
 public:
  /// Height value of a cell never observed.
  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
  /// Height value of a cell with no ground below (infinitely deep hole).
  static constexpr float kHole = -std::numeric_limits<float>::infinity();
  /// Name of the always-present height layer.
  static constexpr const char* kElevation = "elevation";

  /// The most cells a map may have: 40 million (160 MB per layer).
  static constexpr double kMaxCells = 4.0e7;

  /// An empty 0x0 map.
  ElevationMap() = default;
  /// A map covering `bounds` (rounded outwards to whole cells) at `resolution` [m], every elevation
  /// cell set to `fill`. Throws std::invalid_argument beyond kMaxCells (check cellCount first).
  ElevationMap(const Bounds& bounds, double resolution, float fill = kUnknown);

  /// The cells along x and y of a map over `bounds` at `resolution`, rounded as the constructor
  /// rounds them, in floating point (no overflow; infinite or NaN for absurd input).
  static Vec2 cellCounts(const Bounds& bounds, double resolution);

  /// Cell side [m].
  double resolution() const { return resolution_; }
  /// Number of cells along x.
  int cellsX() const { return nx_; }
  /// Number of cells along y.
  int cellsY() const { return ny_; }
  /// Minimum corner of the map [m].
  const Vec2& origin() const { return origin_; }
  /// The covered rectangle [m].
  Bounds bounds() const;
  /// True if the index lies inside the map.
  bool contains(const CellIndex& c) const {
    return c.ix >= 0 && c.iy >= 0 && c.ix < nx_ && c.iy < ny_;
  }
  /// The cell containing p (which may lie outside the map).
  CellIndex index(const Vec2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
            static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
  }
  /// The centre of a cell [m].
  Vec2 center(const CellIndex& c) const {
    return origin_ + resolution_ * Vec2(c.ix + 0.5, c.iy + 0.5);
  }

  /// Elevation of a cell [m]; kUnknown outside the map.
  float at(const CellIndex& c) const { return contains(c) ? elevation_(c.ix, c.iy) : kUnknown; }
  /// z = M_z(x, y): elevation of the cell containing p [m] (NaN unknown, -inf hole).
  float elevation(const Vec2& p) const { return at(index(p)); }
  /// Sets the elevation of an in-map cell [m].
  void set(const CellIndex& c, float z) { elevation_(c.ix, c.iy) = z; }
  /// True for a known height (not unknown, not a hole).
  static bool isGround(float z) { return std::isfinite(z); }
  /// True for an unknown cell.
  static bool isUnknown(float z) { return std::isnan(z); }
  /// True for a hole.
  static bool isHole(float z) { return std::isinf(z) && z < 0; }

  /// The elevation layer (ix, iy) [m].
  const Eigen::MatrixXf& elevationLayer() const { return elevation_; }
  /// The elevation layer, writable.
  Eigen::MatrixXf& elevationLayer() { return elevation_; }
  /// Adds (or resets) a layer filled with `fill` and returns it.
  Eigen::MatrixXf& addLayer(const std::string& name, float fill = 0.0f);
  /// Names of the layers other than "elevation", in alphabetical order.
  std::vector<std::string> layerNames() const;
  /// True if the layer exists.
  bool hasLayer(const std::string& name) const;
  /// A named layer (throws std::out_of_range if absent).
  const Eigen::MatrixXf& layer(const std::string& name) const;
  /// A named layer, writable (throws std::out_of_range if absent).
  Eigen::MatrixXf& layer(const std::string& name);

  /// Calls f(CellIndex) for every cell whose square overlaps the rectangle with positive area
  /// ("belonging to, or overlapping with, the footprint", requirement R1). Cells outside the map
  /// are visited too (they read as unknown), so a footprint off the map is never "fully known".
  /// Returning false from f stops the iteration early; the function returns false then.
  template <class F>
  bool forEachCellIn(const OrientedRect& rect, F&& f) const;
  /// The same, but only the cells inside the map: the work is bounded by the map's size
  /// however large the rectangle (a 10 km patch, a 1e300 m one).
  template <class F>
  bool forEachMapCellIn(const OrientedRect& rect, F&& f) const;
  /// Calls f(CellIndex) for every cell whose square overlaps the disc (positive area), in- or
  /// outside the map; early stop as above.
  template <class F>
  bool forEachCellInDisc(const Vec2& center, double radius, F&& f) const;

  /// y-extent [ylo, yhi] [m] of the convex polygon inside the vertical strip [x0, x1] [m]; false
  /// if empty. The arithmetic of forEachCellIn (callers that precompute per-column data use it to
  /// visit exactly the same cells).
  static bool stripExtent(const std::array<Vec2, 4>& poly, double x0, double x1, double& ylo,
                          double& yhi);

 private:
  template <bool Clip, class F>
  bool visitColumn(int ix, double ylo, double yhi, F& f) const;
  template <bool Clip, class F>
  bool visitRect(const OrientedRect& rect, F& f) const;
  // floor/ceil index of a coordinate, in int range (clamped to [lo, hi] with Clip).
  static int cellIndex(double v, int lo, int hi) {
    return static_cast<int>(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi)));
  }

  Vec2 origin_ = Vec2::Zero();
  double resolution_ = 0.02;
  int nx_ = 0, ny_ = 0;
  Eigen::MatrixXf elevation_;
  std::map<std::string, Eigen::MatrixXf, std::less<>> layers_;
};

// ---- template implementation ----

template <bool Clip, class F>
bool ElevationMap::visitColumn(int ix, double ylo, double yhi, F& f) const {
  // Positive-area overlap: the cell's open y-range must intersect (ylo, yhi).
  constexpr double eps = 1e-9;
  constexpr int kFar = 1 << 30;
  const int lo = Clip ? 0 : -kFar, hi = Clip ? ny_ - 1 : kFar;
  const int iy0 = cellIndex(std::floor((ylo + eps - origin_.y()) / resolution_), lo, hi + 1);
  const int iy1 = cellIndex(std::ceil((yhi - eps - origin_.y()) / resolution_) - 1, lo - 1, hi);
  for (int iy = iy0; iy <= iy1; ++iy)
    if (!f(CellIndex{ix, iy})) return false;
  return true;
}

template <bool Clip, class F>
bool ElevationMap::visitRect(const OrientedRect& rect, F& f) const {
  const auto poly = rect.corners();
  double xmin = poly[0].x(), xmax = poly[0].x();
  for (const auto& p : poly) xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
  constexpr double eps = 1e-9;
  constexpr int kFar = 1 << 30;
  const int lo = Clip ? 0 : -kFar, hi = Clip ? nx_ - 1 : kFar;
  const int ix0 = cellIndex(std::floor((xmin + eps - origin_.x()) / resolution_), lo, hi + 1);
  const int ix1 = cellIndex(std::ceil((xmax - eps - origin_.x()) / resolution_) - 1, lo - 1, hi);
  for (int ix = ix0; ix <= ix1; ++ix) {
    const double x0 = origin_.x() + ix * resolution_, x1 = x0 + resolution_;
    double ylo = 0, yhi = 0;
    if (!stripExtent(poly, x0 + eps, x1 - eps, ylo, yhi)) continue;
    if (yhi - ylo <= 2 * eps) continue;  // touches the strip along a line only
    if (!visitColumn<Clip>(ix, ylo, yhi, f)) return false;
  }
  return true;
}

template <class F>
bool ElevationMap::forEachCellIn(const OrientedRect& rect, F&& f) const {
  return visitRect<false>(rect, f);
}

template <class F>
bool ElevationMap::forEachMapCellIn(const OrientedRect& rect, F&& f) const {
  return visitRect<true>(rect, f);
}

template <class F>
bool ElevationMap::forEachCellInDisc(const Vec2& c, double radius, F&& f) const {
  constexpr double eps = 1e-9;
  constexpr int kFar = 1 << 30;
  const int ix0 =
      cellIndex(std::floor((c.x() - radius + eps - origin_.x()) / resolution_), -kFar, kFar + 1);
  const int ix1 =
      cellIndex(std::ceil((c.x() + radius - eps - origin_.x()) / resolution_) - 1, -kFar - 1, kFar);
  for (int ix = ix0; ix <= ix1; ++ix) {
    const double x0 = origin_.x() + ix * resolution_, x1 = x0 + resolution_;
    const double xc = std::clamp(c.x(), x0, x1);
    const double d2 = radius * radius - (xc - c.x()) * (xc - c.x());
    if (d2 <= eps * eps) continue;
    const double dy = std::sqrt(d2);
    if (!visitColumn<false>(ix, c.y() - dy, c.y() + dy, f)) return false;
  }
  return true;
}

}  // namespace wos
