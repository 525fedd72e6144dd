#pragma once
/// @file raster.hpp
/// A north-up raster of heights (a height-map image or a GeoTIFF band, already converted to
/// metres) and its resampling into an ElevationMap. Conventions (docs/terrain.md "Importing
/// terrain"): pixel (col, row) covers x in [x0 + col px, x0 + (col+1) px) and, row 0 being the
/// top of the image (the maximum y, as in GIS), y in [y1 - (row+1) py, y1 - row py) with
/// y1 = y0 + rows py; (x0, y0) is the raster's lower-left (minimum) corner.

#include <optional>
#include <string>
#include <vector>

#include "wos/terrain/elevation_map.hpp"

namespace wos::importer {

/// A grid of heights in world units, row 0 at the maximum y.
struct HeightRaster {
  int width = 0;               ///< columns [px]
  int height = 0;              ///< rows [px]
  double pixelX = 0.0;         ///< pixel extent along x [m]
  double pixelY = 0.0;         ///< pixel extent along y [m]
  Vec2 origin = Vec2::Zero();  ///< lower-left (minimum x, minimum y) corner of the raster [m]
  std::vector<float> values;   ///< row-major, row 0 first: a height [m], NaN unknown, -inf hole
  /// The covered rectangle [m].
  Bounds bounds() const { return {origin, origin + Vec2(width * pixelX, height * pixelY)}; }
  /// The value of pixel (col, row) [m].
  float at(int col, int row) const {
    return values[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(col)];
  }
};

/// Where and how finely an importer builds its map.
struct MapGeometry {
  std::optional<double> resolution;  ///< cell side [m]; none: the input's own (pixel size)
  std::optional<Bounds> bounds;      ///< covered rectangle [m]; none: the input's extent
};

/// Checks a requested geometry (finite positive resolution within the scenario range
/// [kMinResolution, kMaxResolution], min < max bounds, at most ElevationMap::kMaxCells cells);
/// throws InputError naming `source` and the field (resolution, bounds).
void checkGeometry(const Bounds& bounds, double resolution, const std::string& source);

/// Resamples `raster` into a map: each cell takes the maximum of the raster pixels that overlap
/// it with positive area (thin walls are kept at any resolution); a cell that overlaps an unknown
/// pixel is unknown, else one over a hole pixel is a hole (conservative: the planner never sees
/// ground that was not all observed); a cell overlapping no pixel is unknown. With the pixel size
/// as resolution and a grid-aligned origin this is a copy, pixel by pixel. Throws InputError
/// naming `source` for a bad geometry.
ElevationMap rasterToMap(const HeightRaster& raster, const MapGeometry& geometry,
                         const std::string& source);

}  // namespace wos::importer
