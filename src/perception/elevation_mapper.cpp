#include "wos/perception/elevation_mapper.hpp"

#include <algorithm>
#include <cmath>

namespace wos::perception {

namespace {
constexpr float kNaN = ElevationMap::kUnknown;
}

ElevationMapper::ElevationMapper(const Bounds& bounds, double resolution,
                                 ElevationMapperParams params)
    : params_(params), global_(bounds, resolution, ElevationMap::kUnknown) {
  global_.addLayer(kVarianceLayer, kNaN);
  localCells_ = std::max(1, static_cast<int>(std::ceil(params_.localSize / resolution)));
  localHeight_ = Eigen::MatrixXf::Constant(localCells_, localCells_, kNaN);
  localVariance_ = localHeight_;
  shiftHeight_ = localHeight_;
  shiftVariance_ = localHeight_;
  scanHeight_ = localHeight_;
  scanVariance_ = localHeight_;
  touched_.reserve(static_cast<std::size_t>(localCells_) * localCells_);
  recenter(0.5 * (bounds.min + bounds.max));
}

Bounds ElevationMapper::localBounds() const {
  const double r = global_.resolution();
  const Vec2 lo = global_.origin() + r * Vec2(localOrigin_.ix, localOrigin_.iy);
  return {lo, lo + r * Vec2(localCells_, localCells_)};
}

float ElevationMapper::localHeight(const Vec2& p) const {
  const CellIndex g = global_.index(p);
  const int i = g.ix - localOrigin_.ix, j = g.iy - localOrigin_.iy;
  if (i < 0 || j < 0 || i >= localCells_ || j >= localCells_) return kNaN;
  return localHeight_(i, j);
}

void ElevationMapper::recenter(const Vec2& center) {
  const CellIndex c = global_.index(center);
  const CellIndex origin{c.ix - localCells_ / 2, c.iy - localCells_ / 2};
  const int di = origin.ix - localOrigin_.ix, dj = origin.iy - localOrigin_.iy;
  // New local cells read from the old local map where they overlap, else from the global map.
  for (int j = 0; j < localCells_; ++j)
    for (int i = 0; i < localCells_; ++i) {
      const int oi = i + di, oj = j + dj;
      if (oi >= 0 && oj >= 0 && oi < localCells_ && oj < localCells_) {
        shiftHeight_(i, j) = localHeight_(oi, oj);
        shiftVariance_(i, j) = localVariance_(oi, oj);
      } else {
        const CellIndex g{origin.ix + i, origin.iy + j};
        const bool in = global_.contains(g);
        shiftHeight_(i, j) = in ? global_.at(g) : kNaN;
        shiftVariance_(i, j) = in ? global_.layer(kVarianceLayer)(g.ix, g.iy) : kNaN;
      }
    }
  localHeight_.swap(shiftHeight_);
  localVariance_.swap(shiftVariance_);
  localOrigin_ = origin;
}

void ElevationMapper::seed(const ElevationMap& known, double variance) {
  std::lock_guard<std::mutex> lock(globalMutex_);
  Eigen::MatrixXf& gv = global_.layer(kVarianceLayer);
  for (int iy = 0; iy < known.cellsY(); ++iy)
    for (int ix = 0; ix < known.cellsX(); ++ix) {
      const float z = known.at({ix, iy});
      if (!ElevationMap::isGround(z)) continue;
      const CellIndex g = global_.index(known.center({ix, iy}));
      if (!global_.contains(g)) continue;
      global_.set(g, z);
      gv(g.ix, g.iy) = static_cast<float>(variance);
      const int i = g.ix - localOrigin_.ix, j = g.iy - localOrigin_.iy;
      if (i >= 0 && j >= 0 && i < localCells_ && j < localCells_) {
        localHeight_(i, j) = z;
        localVariance_(i, j) = static_cast<float>(variance);
      }
    }
}

void ElevationMapper::fuse(int i, int j, float p, float var) {
  float& h = localHeight_(i, j);
  float& s2 = localVariance_(i, j);
  var = std::max(var, static_cast<float>(params_.minVariance));
  if (std::isnan(h)) {
    h = p;
    s2 = var;
    return;
  }
  // Innovation gate: the difference has variance s2 + var.
  const float m = std::abs(p - h) / std::sqrt(s2 + var);
  if (m > params_.mahalanobisThreshold) {
    if (p > h + params_.minReplaceJump) {
      h = p;
      s2 = var;
    } else {
      s2 += static_cast<float>(params_.lowerPointVariancePenalty);
    }
    return;
  }
  h = (var * h + s2 * p) / (s2 + var);
  s2 = std::max(s2 * var / (s2 + var), static_cast<float>(params_.minVariance));
}

void ElevationMapper::integrate(const PointCloud& cloud) {
  touched_.clear();
  for (std::size_t k = 0; k < cloud.points.size(); ++k) {
    const Eigen::Vector3f& p = cloud.points[k];
    const CellIndex g = global_.index(Vec2(p.x(), p.y()));
    const int i = g.ix - localOrigin_.ix, j = g.iy - localOrigin_.iy;
    if (i < 0 || j < 0 || i >= localCells_ || j >= localCells_) continue;
    float& sh = scanHeight_(i, j);
    if (std::isnan(sh)) {
      touched_.push_back({i, j});
      sh = p.z();
      scanVariance_(i, j) = cloud.heightVariance[k];
    } else if (p.z() > sh) {
      sh = p.z();
      scanVariance_(i, j) = cloud.heightVariance[k];
    }
  }
  for (const CellIndex& c : touched_) {
    fuse(c.ix, c.iy, scanHeight_(c.ix, c.iy), scanVariance_(c.ix, c.iy));
    scanHeight_(c.ix, c.iy) = kNaN;
  }
  std::lock_guard<std::mutex> lock(globalMutex_);
  Eigen::MatrixXf& gv = global_.layer(kVarianceLayer);
  for (const CellIndex& c : touched_) {
    const CellIndex g{localOrigin_.ix + c.ix, localOrigin_.iy + c.iy};
    if (!global_.contains(g)) continue;
    const float s2 = localVariance_(c.ix, c.iy);
    if (s2 > params_.maxVariance) continue;
    global_.set(g, localHeight_(c.ix, c.iy));
    gv(g.ix, g.iy) = s2;
  }
}

ElevationMap ElevationMapper::snapshot() const {
  std::lock_guard<std::mutex> lock(globalMutex_);
  return global_;
}

}  // namespace wos::perception
