// Fusion of a point cloud into an elevation map with the on-line mapper, and level snapping.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "wos/core/error.hpp"
#include "wos/import/point_cloud.hpp"

namespace wos::importer {

namespace {
// Side of the mapper's local map the importer works in, tile by tile [cells].
constexpr int kTileCells = 1024;
}  // namespace

ElevationMap fuseCloud(const std::vector<Eigen::Vector3f>& points, const CloudFusionOptions& o,
                       const std::string& source) {
  if (!(o.sigma > 0 && o.sigma <= 0.1))
    throw InputError(source, "sigma", "the points' height sigma must lie in (0, 0.1] m",
                     fmt::format("{}", o.sigma));
  if (!(o.sigma * o.sigma <= o.mapper.maxVariance))
    throw InputError(source, "sigma",
                     "sigma^2 above the mapper's maxVariance (no cell would be kept)",
                     fmt::format("{}", o.sigma));
  if (points.empty()) throw InputError(source, "points", "the cloud has no (finite) point");
  if (points.size() >= (std::uint64_t{1} << 32))
    throw InputError(source, "points", "more than 4 billion points", std::to_string(points.size()));
  const double r = o.geometry.resolution.value_or(0.02);
  Bounds b;
  if (o.geometry.bounds) {
    b = *o.geometry.bounds;
  } else {
    b.min = b.max = points.front().head<2>().cast<double>();
    for (const auto& p : points) {
      b.min = b.min.cwiseMin(p.head<2>().cast<double>());
      b.max = b.max.cwiseMax(p.head<2>().cast<double>());
    }
    // A point on the maximum border belongs to a cell of the map; a one-point cloud gets a cell.
    b.max += Vec2::Constant(1e-6 * r);
  }
  checkGeometry(b, r, source);
  // The map's geometry (the mapper builds the same from b and r).
  const ElevationMap grid(b, r, 0.0f);
  const int nx = grid.cellsX(), ny = grid.cellsY();
  const int tile = std::min(kTileCells, std::max(nx, ny));
  const int tilesY = (ny + tile - 1) / tile;

  // Points in the map, ordered by tile, then cell, then file order.
  struct Keyed {
    std::uint64_t key;  // tile, then cell
    std::uint32_t index;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const CellIndex c = grid.index(points[k].head<2>().cast<double>());
    if (!grid.contains(c)) continue;
    const std::uint64_t t = static_cast<std::uint64_t>(c.ix / tile) * tilesY + c.iy / tile;
    const std::uint64_t cell = static_cast<std::uint64_t>(c.ix) * ny + c.iy;
    keyed.push_back(
        {t * static_cast<std::uint64_t>(nx) * ny + cell, static_cast<std::uint32_t>(k)});
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const Keyed& a, const Keyed& c) { return a.key < c.key; });

  perception::ElevationMapperParams params = o.mapper;
  params.localSize = (tile + 2) * r;
  perception::ElevationMapper mapper(b, r, params);
  const float variance = static_cast<float>(o.sigma * o.sigma);
  const std::uint64_t cells = static_cast<std::uint64_t>(nx) * ny;
  perception::PointCloud pass;
  std::vector<std::uint32_t> rank;  // rank of each point of the tile within its cell
  std::size_t begin = 0;
  while (begin < keyed.size()) {
    const std::uint64_t t = keyed[begin].key / cells;
    std::size_t end = begin;
    while (end < keyed.size() && keyed[end].key / cells == t) ++end;
    // The local map over this tile (one cell of margin), then the tile's points in passes.
    const int tx = static_cast<int>(t / tilesY), ty = static_cast<int>(t % tilesY);
    const int local = static_cast<int>(std::ceil(params.localSize / r));
    const CellIndex centreCell{tx * tile - 1 + local / 2, ty * tile - 1 + local / 2};
    mapper.recenter(grid.center(centreCell));
    rank.assign(end - begin, 0);
    std::uint32_t maxRank = 0;
    for (std::size_t k = begin + 1; k < end; ++k)
      if (keyed[k].key == keyed[k - 1].key) {
        rank[k - begin] = rank[k - 1 - begin] + 1;
        maxRank = std::max(maxRank, rank[k - begin]);
      }
    std::vector<std::uint32_t> order(end - begin);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t c) { return rank[a] < rank[c]; });
    std::size_t k = 0;
    for (std::uint32_t pr = 0; pr <= maxRank; ++pr) {
      pass.clear();
      for (; k < order.size() && rank[order[k]] == pr; ++k) {
        pass.points.push_back(points[keyed[begin + order[k]].index]);
        pass.heightVariance.push_back(variance);
      }
      mapper.integrate(pass);
    }
    begin = end;
  }
  ElevationMap map = mapper.snapshot();
  if (o.snap) snapToLevels(map, *o.snap);
  return map;
}

LevelSnapResult snapToLevels(ElevationMap& map, const LevelSnapOptions& o) {
  if (!(o.tolerance > 0 && std::isfinite(o.tolerance)))
    throw InputError("level snapping", "tolerance", "must be > 0 [m]",
                     fmt::format("{}", o.tolerance));
  LevelSnapResult res;
  Eigen::MatrixXf& z = map.elevationLayer();
  double lo = INFINITY, hi = -INFINITY;
  std::size_t known = 0;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (std::isfinite(z(i))) {
      lo = std::min(lo, static_cast<double>(z(i)));
      hi = std::max(hi, static_cast<double>(z(i)));
      ++known;
    }
  if (known == 0) return res;
  // Bins of tolerance / 8; a level's window is 16 bins = 2 tolerance (coarser bins if the range
  // would need more than 10 million).
  double bin = o.tolerance / 8;
  bin = std::max(bin, (hi - lo) / 1e7);
  const int window = std::max(1, static_cast<int>(std::lround(2 * o.tolerance / bin)));
  const std::size_t bins = static_cast<std::size_t>((hi - lo) / bin) + 1;
  const auto binOf = [&](float v) {
    return std::min(bins - 1, static_cast<std::size_t>((v - lo) / bin));
  };
  std::vector<std::uint32_t> count(bins, 0);
  std::vector<double> sum(bins, 0.0);
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (std::isfinite(z(i))) {
      ++count[binOf(z(i))];
      sum[binOf(z(i))] += z(i);
    }
  std::vector<int> level(bins, -1);
  while (static_cast<int>(res.levels.size()) < o.maxLevels) {
    // The densest window of unclaimed bins.
    std::size_t bestStart = 0, bestEnd = 0;
    std::uint64_t best = 0, run = 0;
    std::size_t start = 0;
    for (std::size_t k = 0; k < bins; ++k) {
      if (level[k] >= 0) {
        run = 0;
        start = k + 1;
        continue;
      }
      run += count[k];
      if (k - start + 1 > static_cast<std::size_t>(window)) run -= count[start++];
      if (run > best) best = run, bestStart = start, bestEnd = k + 1;
    }
    if (best < static_cast<std::uint64_t>(std::max(1, o.minCells))) break;
    double s = 0;
    for (std::size_t k = bestStart; k < bestEnd; ++k) {
      s += sum[k];
      level[k] = static_cast<int>(res.levels.size());
    }
    res.levels.push_back(s / static_cast<double>(best));
  }
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (std::isfinite(z(i))) {
      const int l = level[binOf(z(i))];
      if (l >= 0) {
        z(i) = static_cast<float>(res.levels[static_cast<std::size_t>(l)]);
        ++res.snapped;
      } else {
        ++res.unsnapped;
      }
    }
  return res;
}

}  // namespace wos::importer
