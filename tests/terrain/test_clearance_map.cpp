#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wos/terrain/clearance_map.hpp"

using namespace wos;

namespace {

// Brute force: the distance from each cell centre to the nearest differing cell centre, with the
// ring of cells just outside the map counting as differing.
Eigen::MatrixXf bruteForce(const ElevationMap& m, double threshold) {
  const int nx = m.cellsX(), ny = m.cellsY();
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(nx, ny);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy) {
      const float z = m.at({ix, iy});
      if (!ElevationMap::isGround(z)) continue;
      double best = 1e300;
      for (int jx = -1; jx <= nx; ++jx)
        for (int jy = -1; jy <= ny; ++jy) {
          const bool inside = jx >= 0 && jy >= 0 && jx < nx && jy < ny;
          const float w = inside ? m.at({jx, jy}) : ElevationMap::kUnknown;
          if (ElevationMap::isGround(w) && std::abs(w - z) <= threshold) continue;
          best = std::min(best, std::hypot(jx - ix, jy - iy) * m.resolution());
        }
      out(ix, iy) = static_cast<float>(best);
    }
  return out;
}

}  // namespace

TEST(ClearanceMap, MatchesBruteForceOnRandomMaps) {
  std::mt19937 rng(11);
  const float levels[] = {0.0f, 0.08f, 0.16f, 0.24f, 0.4f, 1.2f};
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 5 + trial % 17, ny = 3 + (trial * 7) % 23;
    ElevationMap m(Bounds{Vec2(0, 0), Vec2(nx * 0.02, ny * 0.02)}, 0.02, 0.0f);
    ASSERT_EQ(m.cellsX(), nx);
    ASSERT_EQ(m.cellsY(), ny);
    std::uniform_int_distribution<int> pick(0, 7);
    // Blocky random maps: random rectangles of random levels, plus some holes and unknowns.
    for (int k = 0; k < 6; ++k) {
      std::uniform_int_distribution<int> ux(0, nx - 1), uy(0, ny - 1);
      const int x0 = ux(rng), y0 = uy(rng), x1 = ux(rng), y1 = uy(rng);
      const int p = pick(rng);
      const float z = p < 6 ? levels[p] : (p == 6 ? ElevationMap::kHole : ElevationMap::kUnknown);
      for (int ix = std::min(x0, x1); ix <= std::max(x0, x1); ++ix)
        for (int iy = std::min(y0, y1); iy <= std::max(y0, y1); ++iy) m.set({ix, iy}, z);
    }
    const double threshold = 0.16;
    const Eigen::MatrixXf got = computeClearance(m, threshold);
    const Eigen::MatrixXf want = bruteForce(m, threshold);
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy)
        EXPECT_NEAR(got(ix, iy), want(ix, iy), 1e-5)
            << "trial " << trial << " cell " << ix << "," << iy;
  }
}

TEST(ClearanceMap, StepWithinThresholdIsNotAnObstacle) {
  // Two levels 0.08 m apart (a stair step) do not reduce clearance; a 1 m wall does.
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(2.0, 2.0)}, 0.02, 0.0f);
  for (int ix = 50; ix < 100; ++ix)
    for (int iy = 0; iy < 100; ++iy) m.set({ix, iy}, 0.08f);
  addClearanceLayer(m, 0.16);
  const auto& c = m.layer(kClearanceLayer);
  // Cell (49, 49) is next to the step but its nearest obstacle is the outside ring.
  EXPECT_NEAR(c(49, 49), 0.02f * 50, 1e-5);
  m.set({60, 60}, 1.0f);
  addClearanceLayer(m, 0.16);
  EXPECT_NEAR(m.layer(kClearanceLayer)(60, 63), 0.06f, 1e-5);
  EXPECT_NEAR(m.layer(kClearanceLayer)(60, 60), 0.02f,
              1e-5);  // the wall top: its neighbours differ
}

TEST(ClearanceMap, ManyLevelsAreBinned) {
  // A ramp with 200 distinct heights, 1 mm apart: with threshold 0.16 nothing differs except the
  // outside, so the clearance is the distance to the map border either way.
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(4.0, 0.2)}, 0.02, 0.0f);
  for (int ix = 0; ix < 200; ++ix)
    for (int iy = 0; iy < 10; ++iy) m.set({ix, iy}, 0.001f * ix);
  const Eigen::MatrixXf c = computeClearance(m, 0.16, 16);
  EXPECT_NEAR(c(100, 4), 0.02f * 5, 1e-5);
}

TEST(ClearanceMap, DistanceTransformIsExact) {
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> f(7, 5);
  f.setConstant(false);
  f(1, 1) = true;
  f(6, 4) = true;
  const Eigen::MatrixXf d = squaredDistanceTransform(f);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) {
      const float a = static_cast<float>((i - 1) * (i - 1) + (j - 1) * (j - 1));
      const float b = static_cast<float>((i - 6) * (i - 6) + (j - 4) * (j - 4));
      EXPECT_FLOAT_EQ(d(i, j), std::min(a, b));
    }
  f.setConstant(false);
  EXPECT_TRUE(std::isinf(squaredDistanceTransform(f)(3, 3)));
}
