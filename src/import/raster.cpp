#include "wos/import/raster.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "wos/core/error.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::importer {

void checkGeometry(const Bounds& b, double r, const std::string& source) {
  if (!(r >= kMinResolution && r <= kMaxResolution))
    throw InputError(source, "resolution",
                     fmt::format("must lie in [{:g}, {:g}] m", kMinResolution, kMaxResolution),
                     fmt::format("{}", r));
  const auto finite = [](const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); };
  if (!finite(b.min) || !finite(b.max) || !(b.min.x() < b.max.x()) || !(b.min.y() < b.max.y()))
    throw InputError(source, "bounds", "expected finite XMIN YMIN XMAX YMAX with min < max",
                     fmt::format("[{}, {}, {}, {}]", b.min.x(), b.min.y(), b.max.x(), b.max.y()));
  const Vec2 n = ElevationMap::cellCounts(b, r);
  if (!(n.x() * n.y() <= ElevationMap::kMaxCells))
    throw InputError(source, "bounds", "the map would have more than 40 million cells",
                     fmt::format("{:.0f} x {:.0f} cells", n.x(), n.y()));
}

ElevationMap rasterToMap(const HeightRaster& raster, const MapGeometry& geometry,
                         const std::string& source) {
  const double r = geometry.resolution.value_or(std::min(raster.pixelX, raster.pixelY));
  const Bounds b = geometry.bounds.value_or(raster.bounds());
  checkGeometry(b, r, source);
  ElevationMap map(b, r, ElevationMap::kUnknown);
  if (raster.width <= 0 || raster.height <= 0) return map;
  const double top = raster.origin.y() + raster.height * raster.pixelY;
  // A tolerance of 1e-6 of a pixel keeps aligned grids from touching their neighbours' pixels.
  constexpr double eps = 1e-6;
  for (int ix = 0; ix < map.cellsX(); ++ix) {
    const double x0 = map.origin().x() + ix * r, x1 = x0 + r;
    const int c0 =
        std::max(0, static_cast<int>(std::floor((x0 - raster.origin.x()) / raster.pixelX + eps)));
    const int c1 =
        std::min(raster.width - 1,
                 static_cast<int>(std::ceil((x1 - raster.origin.x()) / raster.pixelX - eps)) - 1);
    if (c0 > c1) continue;
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const double y0 = map.origin().y() + iy * r, y1 = y0 + r;
      // Rows counted from the top: row k covers [top - (k+1) py, top - k py).
      const int r0 = std::max(0, static_cast<int>(std::floor((top - y1) / raster.pixelY + eps)));
      const int r1 = std::min(raster.height - 1,
                              static_cast<int>(std::ceil((top - y0) / raster.pixelY - eps)) - 1);
      if (r0 > r1) continue;
      float best = -std::numeric_limits<float>::infinity();
      bool unknown = false, hole = false, ground = false;
      for (int row = r0; row <= r1 && !unknown; ++row)
        for (int col = c0; col <= c1; ++col) {
          const float v = raster.at(col, row);
          if (ElevationMap::isUnknown(v)) {
            unknown = true;
            break;
          }
          if (ElevationMap::isHole(v)) {
            hole = true;
          } else {
            ground = true;
            best = std::max(best, v);
          }
        }
      if (unknown) continue;
      map.set({ix, iy}, hole || !ground ? ElevationMap::kHole : best);
    }
  }
  return map;
}

}  // namespace wos::importer
