#pragma once
/// @file clearance_map.hpp
/// The clearance map of the paper (Sec. 3.2.2, Eq. 7 and footnote 6): for each cell, the distance
/// [m] from its centre to the centre of the nearest cell whose height differs from it by more than
/// a threshold (max(dz-, dz+) of requirement R2). Holes, unknown cells and the outside of the map
/// count as differing from everything. Computed with an exact Euclidean distance transform
/// (Felzenszwalb & Huttenlocher 2012), once per height level, not with a brute-force search.

#include <Eigen/Core>

#include "wos/terrain/elevation_map.hpp"

namespace wos {

/// Name of the clearance layer written by addClearanceLayer.
inline constexpr const char* kClearanceLayer = "clearance";

/// Computes the clearance of every cell [m]: 0 for holes and unknown cells. Heights equal within
/// 0.1 mm form one level; if there are more than `maxLevels` levels (a fused on-line map), heights
/// are binned into `maxLevels` bins and each bin uses its mean height (documented approximation).
Eigen::MatrixXf computeClearance(const ElevationMap& map, double threshold, int maxLevels = 128);

/// Computes the clearance and stores it as the map's "clearance" layer; returns that layer.
const Eigen::MatrixXf& addClearanceLayer(ElevationMap& map, double threshold);

/// Exact squared Euclidean distance transform [cells^2] of a binary grid: for each cell, the
/// squared distance to the nearest cell where `feature` is true (+inf if there is none).
Eigen::MatrixXf squaredDistanceTransform(
    const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& feature);

}  // namespace wos
