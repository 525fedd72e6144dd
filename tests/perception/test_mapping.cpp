#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "wos/perception/elevation_mapper.hpp"
#include "wos/perception/heightfield_raycast.hpp"

using namespace wos;
using namespace wos::perception;

namespace {

// Ground at 0 with a staircase of 0.08 m steps, 0.3 m deep, starting at x = 1.0 m, and a crate.
ElevationMap stairsWorld() {
  ElevationMap m(Bounds{Vec2(-1, -2), Vec2(4, 2)}, 0.02, 0.0f);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const Vec2 c = m.center({ix, iy});
      if (c.x() > 1.0 && c.x() < 2.2)
        m.set({ix, iy}, 0.08f * (1 + static_cast<int>((c.x() - 1.0) / 0.3)));
      if (c.x() > 1.6 && c.x() < 1.8 && c.y() > 0.6 && c.y() < 0.8) m.set({ix, iy}, 0.5f);
    }
  return m;
}

// True if the cell and its 8 neighbours have the same true height (away from edges).
bool flatAround(const ElevationMap& m, const CellIndex& c) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (m.at({c.ix + dx, c.iy + dy}) != m.at(c)) return false;
  return true;
}

}  // namespace

TEST(Raycast, HitsGroundAtTheExpectedDistance) {
  ElevationMap m(Bounds{Vec2(-5, -5), Vec2(5, 5)}, 0.02, 0.0f);
  const Vec3 o(0, 0, 1.0);
  const Vec3 d = Vec3(1, 0, -1).normalized();
  EXPECT_NEAR(castRay(m, o, d, 10.0), std::sqrt(2.0), 1e-9);
  m.set(m.index(Vec2(0.51, 0.0)), 0.6f);  // a column in the way: hit its side at x = 0.50
  EXPECT_NEAR(castRay(m, o, d, 10.0), 0.5 * std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(std::isnan(castRay(m, o, Vec3(0, 0, 1), 10.0)));  // looking up
}

TEST(DepthToCloud, ReprojectsExactDepthOntoTheSurface) {
  const ElevationMap m = stairsWorld();
  const auto K = CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.7);
  DepthImage img;
  renderDepth(m, K, pose, img);
  PointCloud cloud;
  depthToPointCloud(img, K, pose, StructuredLightNoise{}, cloud);
  ASSERT_GT(cloud.points.size(), 10000u);
  int checked = 0;
  for (const auto& p : cloud.points) {
    const CellIndex c = m.index(Vec2(p.x(), p.y()));
    if (!flatAround(m, c)) continue;
    EXPECT_NEAR(p.z(), m.at(c), 2e-3);
    ++checked;
  }
  EXPECT_GT(checked, 5000);
  for (float v : cloud.heightVariance) EXPECT_GT(v, 0.0f);
}

TEST(ElevationMapper, FusesNoisyFramesToCentimetreAccuracyOnStairs) {
  const ElevationMap truth = stairsWorld();
  const auto K = CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const StructuredLightNoise noise;
  ElevationMapper mapper(truth.bounds(), 0.02);
  mapper.recenter(Vec2(1.0, 0.0));
  std::mt19937_64 rng(5);
  DepthImage img;
  PointCloud cloud;
  for (int frame = 0; frame < 30; ++frame) {
    // The head sways a little while walking forward.
    const CameraPose pose = lookingPose(Vec3(0.01 * frame, 0.02 * std::sin(frame), 1.4), 0.0, 0.7);
    renderDepth(truth, K, pose, img, &noise, &rng);
    depthToPointCloud(img, K, pose, noise, cloud);
    mapper.integrate(cloud);
  }
  const ElevationMap map = mapper.snapshot();
  double sumSq = 0;
  int n = 0, unknownBehind = 0, behind = 0;
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const CellIndex c{ix, iy};
      const Vec2 p = map.center(c);
      if (p.x() < -0.2) {  // behind the camera: never seen
        ++behind;
        unknownBehind += ElevationMap::isUnknown(map.at(c));
        continue;
      }
      if (ElevationMap::isUnknown(map.at(c)) || !flatAround(truth, c)) continue;
      const double e = map.at(c) - truth.at(c);
      sumSq += e * e;
      ++n;
    }
  ASSERT_GT(n, 3000);
  const double rms = std::sqrt(sumSq / n);
  EXPECT_LT(rms, 0.01) << "RMS height error over " << n << " cells";
  EXPECT_EQ(unknownBehind, behind);
  // Fusion reduces the variance below a single measurement's.
  const ElevationMap& m = map;
  const CellIndex c = m.index(Vec2(1.15, 0.0));
  EXPECT_LT(m.layer(kVarianceLayer)(c.ix, c.iy), noise.axialSigma(1.8) * noise.axialSigma(1.8));
  // The crate registers at its top height (a higher point of the same scan wins).
  EXPECT_NEAR(m.elevation(Vec2(1.7, 0.7)), 0.5, 0.03);
}

TEST(ElevationMapper, ObstacleThatAppearsAndLeaves) {
  ElevationMap world(Bounds{Vec2(-1, -2), Vec2(4, 2)}, 0.02, 0.0f);
  const auto K = CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.7);
  ElevationMapper mapper(world.bounds(), 0.02);
  mapper.recenter(Vec2(1.0, 0.0));
  DepthImage img;
  PointCloud cloud;
  const auto look = [&](int frames) {
    for (int i = 0; i < frames; ++i) {
      renderDepth(world, K, pose, img);
      depthToPointCloud(img, K, pose, StructuredLightNoise{}, cloud);
      mapper.integrate(cloud);
    }
  };
  const Vec2 spot(1.5, 0.0);
  look(3);
  EXPECT_NEAR(mapper.snapshot().elevation(spot), 0.0, 0.005);
  for (int ix = 0; ix < world.cellsX(); ++ix)
    for (int iy = 0; iy < world.cellsY(); ++iy) {
      const Vec2 p = world.center({ix, iy});
      if (std::abs(p.x() - 1.5) < 0.15 && std::abs(p.y()) < 0.15) world.set({ix, iy}, 0.3f);
    }
  look(1);  // a higher measurement replaces the cell at once
  EXPECT_NEAR(mapper.snapshot().elevation(spot), 0.3, 0.005);
  for (int ix = 0; ix < world.cellsX(); ++ix)
    for (int iy = 0; iy < world.cellsY(); ++iy) world.set({ix, iy}, 0.0f);
  look(1);  // one lower frame is not enough
  EXPECT_NEAR(mapper.snapshot().elevation(spot), 0.3, 0.005);
  look(60);  // repeated lower observations grow the variance until they pass the gate
  EXPECT_NEAR(mapper.snapshot().elevation(spot), 0.0, 0.02);
}

TEST(ElevationMapper, UnknownUntilSeenAndSeeded) {
  ElevationMap known(Bounds{Vec2(-0.3, -0.3), Vec2(0.3, 0.3)}, 0.02, 0.0f);
  ElevationMapper mapper(Bounds{Vec2(-2, -2), Vec2(2, 2)}, 0.02);
  ElevationMap before = mapper.snapshot();
  EXPECT_TRUE(ElevationMap::isUnknown(before.elevation(Vec2(0, 0))));
  EXPECT_TRUE(before.hasLayer(kVarianceLayer));
  mapper.seed(known, 1e-4);
  const ElevationMap after = mapper.snapshot();
  EXPECT_FLOAT_EQ(after.elevation(Vec2(0, 0)), 0.0f);
  EXPECT_TRUE(ElevationMap::isUnknown(after.elevation(Vec2(1, 1))));
  EXPECT_FLOAT_EQ(mapper.localHeight(Vec2(0.1, 0.1)), 0.0f);
}

TEST(ElevationMapper, RecenterKeepsWhatWasMapped) {
  ElevationMap known(Bounds{Vec2(0.0, 0.0), Vec2(0.4, 0.4)}, 0.02, 0.12f);
  ElevationMapper mapper(Bounds{Vec2(-10, -10), Vec2(10, 10)}, 0.02, {.localSize = 2.0});
  mapper.recenter(Vec2(0, 0));
  mapper.seed(known, 1e-4);
  mapper.recenter(Vec2(0.5, 0.3));
  EXPECT_FLOAT_EQ(mapper.localHeight(Vec2(0.2, 0.2)), 0.12f);
  mapper.recenter(Vec2(5.0, 5.0));  // the seeded area leaves the local map ...
  EXPECT_TRUE(std::isnan(mapper.localHeight(Vec2(0.2, 0.2))));
  mapper.recenter(Vec2(0.0, 0.0));  // ... and comes back from the global map
  EXPECT_FLOAT_EQ(mapper.localHeight(Vec2(0.2, 0.2)), 0.12f);
}

TEST(ElevationMapper, SnapshotsAreConsistentWhileMapping) {
  const ElevationMap truth = stairsWorld();
  const auto K = CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.7);
  ElevationMapper mapper(truth.bounds(), 0.02);
  mapper.recenter(Vec2(1.0, 0.0));
  DepthImage img;
  renderDepth(truth, K, pose, img);
  PointCloud cloud;
  depthToPointCloud(img, K, pose, StructuredLightNoise{}, cloud);
  std::thread writer([&] {
    for (int i = 0; i < 20; ++i) mapper.integrate(cloud);
  });
  for (int i = 0; i < 20; ++i) {
    const ElevationMap s = mapper.snapshot();
    EXPECT_EQ(s.cellsX(), truth.cellsX());
  }
  writer.join();
  EXPECT_NEAR(mapper.snapshot().elevation(Vec2(1.15, 0.0)), 0.08, 0.005);
}
