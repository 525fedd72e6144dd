#pragma once
/// @file elevation_mapper.hpp
/// Elevation mapping (paper Sec. 4.2) after Fankhauser, Bloesch and Hutter 2018 (the paper's
/// ref. 28): each depth frame's point cloud updates a robot-centric local map by a per-cell Kalman
/// fusion of heights with variances; the local map is then integrated into the global map M_z, of
/// which the planner gets a consistent snapshot M_z^j at each step start while mapping goes on.
///
/// Per-cell update with a measurement (p, sigma_p^2) on a cell (h, sigma^2):
/// - unknown cell: h = p, sigma^2 = sigma_p^2;
/// - Mahalanobis distance |p - h| / sqrt(sigma^2 + sigma_p^2) above `mahalanobisThreshold`: if p is
/// higher the
///   measurement replaces the cell (a new obstacle or a vertical surface: the higher point wins);
///   if lower, the cell's variance grows by `lowerPointVariancePenalty` so that repeated lower
///   observations (an obstacle that moved away) eventually pass the gate;
/// - otherwise the Kalman fusion h = (sigma_p^2 h + sigma^2 p) / (sigma^2 + sigma_p^2),
///   sigma^2 = sigma^2 sigma_p^2 / (sigma^2 + sigma_p^2).
/// Within one frame, only the highest point falling in each cell is used ("a higher point of the
/// same scan wins"), so walls register at their top height.

#include <mutex>
#include <vector>

#include "wos/perception/depth_camera.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos::perception {

/// Name of the height-variance layer [m^2].
inline constexpr const char* kVarianceLayer = "variance";

/// Tuning of the elevation mapper.
struct ElevationMapperParams {
  double localSize = 6.0;                     ///< side of the square robot-centric local map [m]
  double mahalanobisThreshold = 2.5;          ///< gate of the Kalman update [-]
  double lowerPointVariancePenalty = 0.0004;  ///< variance added per rejected lower point [m^2]
  double minVariance = 1e-6;                  ///< floor of the cell variance [m^2]
  double maxVariance = 0.01;  ///< cells above this variance are not copied to the global map [m^2]
  /// A point above the gate replaces the cell only if it is higher by more than this (a new
  /// obstacle); a smaller excess is treated like a rejected lower point (its variance grows), so
  /// that noise outliers do not ratchet the heights up frame after frame [m]. 0: always replace.
  double minReplaceJump = 0.0;
};

/// Builds the global elevation map from successive point clouds. integrate() and snapshot() may be
/// called from different threads (a mutex guards the global map).
class ElevationMapper {
 public:
  /// A mapper whose global map covers `bounds` at `resolution` [m], every cell unknown.
  ElevationMapper(const Bounds& bounds, double resolution, ElevationMapperParams params = {});

  /// Seeds the global map with known cells (e.g. the area under the initial stance, the paper's
  /// "limited exogenous knowledge"): every finite cell of `known` is copied with `variance` [m^2].
  void seed(const ElevationMap& known, double variance);
  /// Moves the local map so that it is centred at `center` [m], keeping the overlapping cells.
  void recenter(const Vec2& center);
  /// Fuses one frame's cloud into the local map, then integrates the touched cells into the global
  /// map. Allocation-free once the internal buffers have grown.
  void integrate(const PointCloud& cloud);
  /// A consistent copy of the global map M_z^j (elevation and variance layers).
  ElevationMap snapshot() const;
  /// The area currently covered by the local map [m].
  Bounds localBounds() const;
  /// Local-map height of the cell containing p [m] (NaN if unknown or outside the local map).
  float localHeight(const Vec2& p) const;
  /// The parameters.
  const ElevationMapperParams& params() const { return params_; }

 private:
  void fuse(int i, int j, float p, float var);
  ElevationMapperParams params_;
  ElevationMap global_;                          // M_z, layers elevation + variance
  int localCells_ = 0;                           // side of the local map [cells]
  CellIndex localOrigin_;                        // global index of local cell (0, 0)
  Eigen::MatrixXf localHeight_, localVariance_;  // robot-centric local map (i, j) [m], [m^2]
  Eigen::MatrixXf shiftHeight_, shiftVariance_;  // recenter() double buffers
  mutable std::mutex globalMutex_;
  // Per-frame scratch: the highest point of this scan per local cell.
  Eigen::MatrixXf scanHeight_, scanVariance_;
  std::vector<CellIndex> touched_;
};

}  // namespace wos::perception
