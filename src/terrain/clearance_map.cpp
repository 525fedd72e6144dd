#include "wos/terrain/clearance_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace wos {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// 1D squared distance transform of a sampled function f (Felzenszwalb & Huttenlocher): d[q] =
// min_p (q - p)^2 + f[p]. v, z are scratch of size n and n + 1.
void dt1d(const float* f, float* d, int n, std::vector<int>& v, std::vector<float>& z) {
  int k = 0;
  int first = 0;
  while (first < n && f[first] == kInf) ++first;
  if (first == n) {
    std::fill(d, d + n, kInf);
    return;
  }
  v[0] = first;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (f[q] == kInf) continue;
    const auto intersect = [&](int p) {
      return ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) /
             (2.0f * static_cast<float>(q - p));
    };
    float s = intersect(v[k]);
    while (s <= z[k]) {  // terminates: z[0] = -inf
      --k;
      s = intersect(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<float>(q)) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

Eigen::MatrixXf squaredDistanceTransform(
    const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& feature) {
  const int nx = static_cast<int>(feature.rows()), ny = static_cast<int>(feature.cols());
  Eigen::MatrixXf out(nx, ny);
  const int n = std::max(nx, ny);
  std::vector<int> v(n);
  std::vector<float> z(n + 1), f(n), d(n);
  // Pass 1 along y for each x (columns of the matrix are contiguous in y for fixed x? Eigen is
  // column-major: element (ix, iy) at ix + nx * iy, so a fixed-iy column is contiguous in x).
  Eigen::MatrixXf tmp(nx, ny);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) f[ix] = feature(ix, iy) ? 0.0f : kInf;
    dt1d(f.data(), d.data(), nx, v, z);
    for (int ix = 0; ix < nx; ++ix) tmp(ix, iy) = d[ix];
  }
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) f[iy] = tmp(ix, iy);
    dt1d(f.data(), d.data(), ny, v, z);
    for (int iy = 0; iy < ny; ++iy) out(ix, iy) = d[iy];
  }
  return out;
}

Eigen::MatrixXf computeClearance(const ElevationMap& map, double threshold, int maxLevels) {
  const Eigen::MatrixXf& h = map.elevationLayer();
  const int nx = static_cast<int>(h.rows()), ny = static_cast<int>(h.cols());
  Eigen::MatrixXf clearance = Eigen::MatrixXf::Zero(nx, ny);

  // Distinct ground levels.
  std::vector<float> heights;
  heights.reserve(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      if (ElevationMap::isGround(h(ix, iy))) heights.push_back(h(ix, iy));
  if (heights.empty()) return clearance;
  std::sort(heights.begin(), heights.end());
  std::vector<float> levels;  // representative height of each level
  std::vector<float> upper;   // upper edge of each level's height interval
  for (float z : heights)
    if (levels.empty() || z - upper.back() > 1e-4f) {
      levels.push_back(z);
      upper.push_back(z);
    } else {
      upper.back() = z;
    }
  if (static_cast<int>(levels.size()) > maxLevels) {
    // Bin the sorted heights into maxLevels groups of equal count; each group's mean is its height.
    levels.clear();
    upper.clear();
    const std::size_t per = (heights.size() + maxLevels - 1) / maxLevels;
    for (std::size_t i = 0; i < heights.size(); i += per) {
      const std::size_t j = std::min(heights.size(), i + per);
      double sum = 0;
      for (std::size_t k = i; k < j; ++k) sum += heights[k];
      levels.push_back(static_cast<float>(sum / static_cast<double>(j - i)));
      upper.push_back(heights[j - 1]);
    }
  }
  const auto levelOf = [&](float z) {
    return static_cast<std::size_t>(std::lower_bound(upper.begin(), upper.end(), z) -
                                    upper.begin());
  };

  // Padded grid: a ring of "differing" cells stands for the unknown outside of the map.
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> feature(nx + 2, ny + 2);
  const float r = static_cast<float>(map.resolution());
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const float zl = levels[l];
    bool present = false;
    feature.setConstant(true);
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const float z = h(ix, iy);
        const bool ground = ElevationMap::isGround(z);
        feature(ix + 1, iy + 1) = !ground || std::abs(z - zl) > threshold;
        if (ground && levelOf(z) == l) present = true;
      }
    if (!present) continue;
    const Eigen::MatrixXf d2 = squaredDistanceTransform(feature);
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const float z = h(ix, iy);
        if (ElevationMap::isGround(z) && levelOf(z) == l)
          clearance(ix, iy) = r * std::sqrt(d2(ix + 1, iy + 1));
      }
  }
  return clearance;
}

const Eigen::MatrixXf& addClearanceLayer(ElevationMap& map, double threshold) {
  Eigen::MatrixXf c = computeClearance(map, threshold);
  Eigen::MatrixXf& layer = map.addLayer(kClearanceLayer);
  layer = std::move(c);
  return layer;
}

}  // namespace wos
