#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>

#include <fstream>

#include "import_test_util.hpp"
#include "import_worlds.hpp"
#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/import/point_cloud.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::importer;

namespace {

std::filesystem::path dir() {
  return wos::test::tempDir("import-cloud");
}

const std::vector<Eigen::Vector3f> kPoints = {
    {0.5f, -1.25f, 0.125f}, {1e3f, 2e-3f, -7.5f}, {-0.0f, 3.0f, 0.08f}};

// True (as a gtest assertion) if `got` holds exactly `want`.
::testing::AssertionResult samePoints(const CloudPoints& got,
                                      const std::vector<Eigen::Vector3f>& want) {
  if (got.points.size() != want.size())
    return ::testing::AssertionFailure() << got.points.size() << " points, want " << want.size();
  for (std::size_t i = 0; i < want.size(); ++i)
    if (got.points[i] != want[i])
      return ::testing::AssertionFailure() << "point " << i << ": " << got.points[i].transpose();
  return ::testing::AssertionSuccess();
}

// True if the cell and its 8 neighbours have the same height in `m` (away from edges).
bool flatAround(const ElevationMap& m, const CellIndex& c) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (m.at({c.ix + dx, c.iy + dy}) != m.at(c)) return false;
  return true;
}

}  // namespace

TEST(PointCloudFiles, PlyInEveryEncodingReadsTheSamePoints) {
  for (const auto f : {itest::PlyFormat::Ascii, itest::PlyFormat::BinaryLittleEndian,
                       itest::PlyFormat::BinaryBigEndian}) {
    const auto path = dir() / "three.ply";
    itest::writePly(path, kPoints, f);
    EXPECT_TRUE(samePoints(readPointCloud(path.string()), kPoints)) << static_cast<int>(f);
  }
  // Double coordinates, CRLF line ends, a non-finite vertex skipped, an element before the
  // vertices skipped.
  std::string ply =
      "ply\r\nformat binary_little_endian 1.0\r\nelement camera 1\r\nproperty list uchar float "
      "k\r\nproperty int id\r\nelement vertex 2\r\nproperty double z\r\nproperty double y\r\n"
      "property double x\r\nend_header\r\n";
  const auto putF = [&](float v) { ply.append(reinterpret_cast<const char*>(&v), 4); };
  const auto putD = [&](double v) { ply.append(reinterpret_cast<const char*>(&v), 8); };
  ply += '\x02';
  putF(1.0f);
  putF(2.0f);
  ply.append("\x05\x00\x00\x00", 4);
  for (double v : {3.0, 2.0, 1.0}) putD(v);
  for (double v : {std::nan(""), 0.0, 0.0}) putD(v);
  const CloudPoints c = parsePly(ply, "doubles.ply");
  EXPECT_TRUE(samePoints(c, {{1.0f, 2.0f, 3.0f}}));
  EXPECT_EQ(c.skipped, 1u);
}

TEST(PointCloudFiles, PcdAsciiAndBinary) {
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 "
      "4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  std::string ascii = header + "DATA ascii\n";
  for (const auto& p : kPoints)
    ascii += fmt::format("{:.9g} {:.9g} {:.9g} 4278190080\n", p.x(), p.y(), p.z());
  EXPECT_TRUE(samePoints(parsePcd(ascii, "a.pcd"), kPoints));
  std::string binary = header + "DATA binary\n";
  for (const auto& p : kPoints) {
    binary.append(reinterpret_cast<const char*>(p.data()), 12);
    binary.append("\0\0\0\xff", 4);
  }
  EXPECT_TRUE(samePoints(parsePcd(binary, "b.pcd"), kPoints));
  EXPECT_EQ(itest::inputErrorField([&] { parsePcd(header + "DATA binary_compressed\n", "c.pcd"); }),
            "DATA");
  EXPECT_EQ(itest::inputErrorField([&] { parsePcd(binary.substr(0, binary.size() - 3), "t.pcd"); }),
            "POINTS");
}

TEST(PointCloudFiles, HeaderCountsAreNeverTrustedBeyondTheData) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex ";
  const std::string props = "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  // 4 billion vertices claimed, 12 bytes present: refused before reserving anything.
  EXPECT_EQ(itest::inputErrorField(
                [&] { parsePly(head + "4000000000" + props + std::string(12, '\0'), "big.ply"); }),
            "element vertex");
  EXPECT_EQ(
      itest::inputErrorField([&] { parsePly(head + "99999999999999999999" + props, "huge.ply"); }),
      "header line 3");
  EXPECT_TRUE(
      samePoints(parsePly(head + "1" + props + std::string(12, '\0'), "one.ply"), {{0, 0, 0}}));
  // A list whose length runs past the end of the data.
  EXPECT_EQ(itest::inputErrorField([&] {
              parsePly(
                  "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty list uchar "
                  "double w\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                  "\xff" +
                      std::string(20, '\0'),
                  "list.ply");
            }),
            "element vertex[0].w");
  EXPECT_EQ(itest::inputErrorField([&] {
              parsePly("ply\nformat ascii 1.0\nelement vertex 2" + props.substr(0, props.size()) +
                           "1 2 3\n4 five 6\n",
                       "nan.ply");
            }),
            "element vertex[1].y");
  EXPECT_EQ(itest::inputErrorField([&] {
              parsePly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
                       "noz.ply");
            }),
            "vertex");
  EXPECT_EQ(itest::inputErrorField(
                [&] { parsePly("ply\nformat ascii 1.0\nelement vertex 1\n", "nohead.ply"); }),
            "header");
  EXPECT_EQ(itest::inputErrorField([&] { parsePly("solid x\n", "stl.ply"); }), "magic");
  EXPECT_EQ(itest::inputErrorField([&] { readPointCloud((dir() / "x.xyz").string()); }),
            "extension");
}

TEST(CloudFusion, EveryPointOfACellIsFusedAndEmptyCellsStayUnknown) {
  // 100 points on one cell alternating 0.09 / 0.11 m: fused to their mean, 0.10 m (the mapper
  // alone, given them as one frame, would keep only the highest).
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.push_back({0.01f, 0.01f, i % 2 ? 0.09f : 0.11f});
  pts.push_back({0.5f, 0.5f, 0.0f});
  CloudFusionOptions o;
  o.geometry.bounds = Bounds{Vec2(0, 0), Vec2(0.6, 0.6)};
  const ElevationMap m = fuseCloud(pts, o, "test");
  EXPECT_NEAR(m.at({0, 0}), 0.10, 1e-4);
  EXPECT_NEAR(m.at({25, 25}), 0.0, 1e-6);
  EXPECT_TRUE(ElevationMap::isUnknown(m.at({10, 10})));
  EXPECT_LT(m.layer(perception::kVarianceLayer)(0, 0), 0.01 * 0.01 / 50);
  // A wall point 0.5 m above the floor wins (the mapper's higher-point rule), whatever the order.
  pts = {{0.01f, 0.01f, 0.0f}, {0.01f, 0.01f, 0.5f}, {0.01f, 0.01f, 0.0f}};
  EXPECT_NEAR(fuseCloud(pts, o, "test").at({0, 0}), 0.5, 1e-6);
  EXPECT_EQ(itest::inputErrorField([&] { fuseCloud({}, o, "empty"); }), "points");
  o.sigma = 0;
  EXPECT_EQ(itest::inputErrorField([&] { fuseCloud(pts, o, "s"); }), "sigma");
}

TEST(CloudFusion, TilesCoverAMapLargerThanOneLocalMap) {
  // 30 x 0.3 m at 0.01 m: 3000 cells along x, three tiles of the mapper's local map.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back({0.005f + 0.01f * i, 0.15f, 0.001f * (i / 100)});
  CloudFusionOptions o;
  o.geometry = {.resolution = 0.01, .bounds = Bounds{Vec2(0, 0), Vec2(30, 0.3)}};
  const ElevationMap m = fuseCloud(pts, o, "test");
  for (int i = 0; i < 3000; ++i) ASSERT_NEAR(m.at({i, 15}), 0.001 * (i / 100), 1e-6) << i;
  EXPECT_TRUE(ElevationMap::isUnknown(m.at({5, 5})));
}

TEST(LevelSnap, NoisyLevelsBecomeExactAndOutliersStay) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(2, 1)}, 0.02);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.003);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy)
      m.set({ix, iy}, static_cast<float>((ix < 50 ? 0.0 : 0.08) + n(rng)));
  m.set({10, 10}, 0.04f);  // an edge cell between the levels stays as it is
  m.set({11, 10}, ElevationMap::kUnknown);
  const LevelSnapResult r = snapToLevels(m, {});
  ASSERT_EQ(r.levels.size(), 2u);
  EXPECT_EQ(r.unsnapped, 1u);
  EXPECT_EQ(r.snapped, 100u * 50u - 2u);
  EXPECT_NEAR(m.at({0, 0}), 0.0, 0.001);
  EXPECT_NEAR(m.at({99, 49}), 0.08, 0.001);
  EXPECT_EQ(m.at({0, 0}), m.at({49, 3}));  // one height per level
  EXPECT_EQ(m.at({50, 0}), m.at({99, 3}));
  EXPECT_FLOAT_EQ(m.at({10, 10}), 0.04f);
  EXPECT_TRUE(ElevationMap::isUnknown(m.at({11, 10})));
}

TEST(CloudFusion, NoisyDepthCameraCloudOfStairsMatchesTheTruthAndIsPlanned) {
  const auto ply = itest::writeStairsPly(dir());
  const CloudPoints cloud = readPointCloud(ply.string());
  ASSERT_GT(cloud.points.size(), 100000u);
  const Scenario s = itest::stairsWorld();
  const ElevationMap truth = buildElevationMap(s);
  CloudFusionOptions o;
  o.geometry.bounds = s.bounds;
  ElevationMap fused = fuseCloud(cloud.points, o, ply.string());
  ASSERT_EQ(fused.cellsX(), truth.cellsX());
  // Coverage and accuracy on the cells the cameras saw: the walkable levels away from height
  // edges (truth <= 0.16 m: the floor and the treads), and the wall (1.2 m).
  int known = 0, flat = 0, within = 0, wall = 0, wallLowInside = 0;
  double sumSq = 0;
  for (int ix = 0; ix < truth.cellsX(); ++ix)
    for (int iy = 0; iy < truth.cellsY(); ++iy) {
      const float z = fused.at({ix, iy});
      if (ElevationMap::isUnknown(z)) continue;
      ++known;
      if (truth.at({ix, iy}) > 1.0f) {
        ++wall;
        // A wall cell reading walkable height other than on the wall's border.
        wallLowInside += z < 0.3f && flatAround(truth, {ix, iy});
        continue;
      }
      if (!flatAround(truth, {ix, iy})) continue;
      const double e = z - truth.at({ix, iy});
      sumSq += e * e;
      within += std::abs(e) <= 0.01;
      ++flat;
    }
  const double knownFraction = static_cast<double>(known) / (truth.cellsX() * truth.cellsY());
  const double withinFraction = static_cast<double>(within) / flat;
  std::cout << "fused stairs cloud: " << cloud.points.size() << " points, known fraction "
            << knownFraction << "; " << flat << " flat walkable cells: " << withinFraction
            << " within 1 cm, RMS error " << std::sqrt(sumSq / flat) << " m; " << wall
            << " wall cells known, " << wallLowInside << " inside the wall below 0.3 m\n";
  EXPECT_GT(knownFraction, 0.85);
  EXPECT_GT(withinFraction, 0.98);
  // Wall cells reached only by the low points of the wall's faces (its top is seen in part) read
  // low: single cells, no sole fits on them (the foothold check below).
  EXPECT_LT(wallLowInside, wall / 4);
  // The fused map does not plan with the off-line planner's "same height" of 0.1 mm (not even
  // one step); snapped onto levels it does.
  planning::PlannerParameters params;
  params.footprintMargin = 0.01;
  EXPECT_FALSE(itest::planOn(s, fused, 2000, params).has_value());
  ElevationMap snapped = fused;
  const LevelSnapResult lr = snapToLevels(snapped, {});
  std::cout << "levels:";
  for (double l : lr.levels) std::cout << " " << l;
  std::cout << " (" << lr.snapped << " cells snapped, " << lr.unsnapped << " not)\n";
  EXPECT_NEAR(lr.levels[0], 0.0, 0.002);  // the floor, the most extended level
  const auto plan = itest::planOn(s, snapped, 60000, params);
  ASSERT_TRUE(plan.has_value());
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  // The mapper puts a riser's points in the cell in front of it (the higher point wins), so a
  // step may read up to one cell deeper than it is; with footprint_margin m a foothold then
  // overhangs a true edge by at most r - m = 1 cm: each sole shrunk by 1 cm on every side lies
  // on one true height, the plan's.
  for (const Footstep& f : plan->footsteps) {
    const OrientedRect inner{f.xy(), f.theta, s.foot.length - 0.02 - 1e-6,
                             s.foot.width - 0.02 - 1e-6};
    const auto z = footprintHeight(truth, inner);
    ASSERT_TRUE(z.has_value()) << "a foothold over a true edge at " << f.xy().transpose();
    EXPECT_NEAR(*z, f.position.z(), 0.005);
  }
}
