#pragma once
/// @file point_cloud.hpp
/// Point-cloud files (PLY and PCD) and their fusion into an elevation map with the on-line
/// case's mapper (perception::ElevationMapper, paper Sec. 4.2), plus the optional level snapping
/// that makes a fused, noisy map plannable by the off-line planner (docs/terrain.md).

#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wos/import/raster.hpp"
#include "wos/perception/elevation_mapper.hpp"

namespace wos::importer {

/// The points read from a cloud file.
struct CloudPoints {
  std::vector<Eigen::Vector3f> points;  ///< finite points [m]
  std::size_t skipped = 0;              ///< vertices with a NaN or infinite coordinate
};

/// Parses a PLY file held in memory: format ascii, binary_little_endian or binary_big_endian
/// 1.0; the element "vertex" with properties x, y, z of any scalar type (others, list
/// properties and other elements are skipped). Bounded: header counts are never trusted beyond
/// the data present. Errors -> InputError(source, field, problem, value).
CloudPoints parsePly(const std::string& bytes, const std::string& source);
/// Parses a PCD file (v0.7) held in memory: DATA ascii or binary, FIELDS with x, y, z of type F
/// (size 4 or 8) or any integer type; binary_compressed is refused.
CloudPoints parsePcd(const std::string& bytes, const std::string& source);
/// Reads a .ply or .pcd file (by extension, case-insensitive).
CloudPoints readPointCloud(const std::string& path);

/// Level snapping (a world of stairs is made of horizontal patches, assumption A1): the fused
/// heights are grouped into levels, greedily densest first, each level the cells within a window
/// of 2 `tolerance` around the densest height not yet claimed, holding at least `minCells` cells;
/// every cell of a level takes the level's mean height. Cells in no level keep their height.
struct LevelSnapOptions {
  double tolerance = 0.015;  ///< half-width of a level's window [m]
  int minCells = 50;         ///< fewest cells of a level [-]
  int maxLevels = 256;       ///< most levels [-]
};

/// Summary of a level snapping.
struct LevelSnapResult {
  std::vector<double> levels;  ///< level heights, in the order found [m]
  std::size_t snapped = 0;     ///< cells moved onto a level
  std::size_t unsnapped = 0;   ///< known cells left as they were
};

/// Snaps the elevation layer of `map` onto levels (see LevelSnapOptions).
LevelSnapResult snapToLevels(ElevationMap& map, const LevelSnapOptions& options);

/// How a cloud is fused into a map.
struct CloudFusionOptions {
  MapGeometry geometry;  ///< resolution (default 0.02 m) and bounds (default: the cloud's x-y box)
  /// Standard deviation of each point's height, the measurement sigma of the mapper's Kalman
  /// update [m] (0 < sigma <= 0.1 m).
  double sigma = 0.01;
  /// The mapper's tuning; localSize is replaced by the tile size the importer works in.
  perception::ElevationMapperParams mapper = defaultMapperParams();
  /// Snap the fused heights onto levels (none: keep them as fused).
  std::optional<LevelSnapOptions> snap;
  /// The mapper's tuning for imports: as the on-line walk's, outliers up to 5 cm above a cell do
  /// not replace it; the world is static, so a rejected lower point is dropped (no variance
  /// penalty: the cell of a step's edge keeps the top of the step, as buildElevationMap's
  /// conservative rule); every fused cell is kept (maxVariance 0.01 m^2).
  static perception::ElevationMapperParams defaultMapperParams() {
    perception::ElevationMapperParams p;
    p.minReplaceJump = 0.05;
    p.lowerPointVariancePenalty = 0.0;
    return p;
  }
};

/// Fuses `points` into an elevation map (layers elevation and variance) with the on-line
/// mapper: the points are fed in passes so that each pass holds at most one point per cell (the
/// mapper keeps only the highest point of a cell within one frame), so every point of a cell is
/// Kalman-fused with its `sigma`. Cells no point falls into stay unknown; points outside the
/// bounds are ignored. Throws InputError naming `source` for bad options or an empty cloud.
ElevationMap fuseCloud(const std::vector<Eigen::Vector3f>& points,
                       const CloudFusionOptions& options, const std::string& source);

}  // namespace wos::importer
