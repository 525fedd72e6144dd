#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "wos/core/error.hpp"
#include "wos/viz/map_painter.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos::viz {
namespace {

namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  return test::tempFile("wos_test_viz", name);
}

using test::Png;

::testing::AssertionResult near(const Rgba& got, const Rgba& want, double tol = 2.5 / 255.0) {
  return test::near(got, want, tol);
}

// A 2 m x 1 m map at 0.05 m: ground at 0 with a hole square, an obstacle square and an unknown
// square, each 0.3 m wide.
ElevationMap testMap() {
  ElevationMap map(Bounds{Vec2(0, 0), Vec2(2, 1)}, 0.05, 0.0f);
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const Vec2 c = map.center({ix, iy});
      if (c.x() > 0.2 && c.x() < 0.5 && c.y() > 0.2 && c.y() < 0.5)
        map.set({ix, iy}, ElevationMap::kHole);
      if (c.x() > 0.8 && c.x() < 1.1 && c.y() > 0.2 && c.y() < 0.5) map.set({ix, iy}, 1.0f);
      if (c.x() > 1.4 && c.x() < 1.7 && c.y() > 0.2 && c.y() < 0.5)
        map.set({ix, iy}, ElevationMap::kUnknown);
      if (c.y() > 0.7) map.set({ix, iy}, 0.08f);
    }
  return map;
}

PainterOptions fixedLayout() {
  PainterOptions o;
  o.pixelsPerMetre = 100.0;
  o.margin = 10;
  o.titleHeight = 30;
  o.footerHeight = 40;
  o.legendWidth = 180;
  return o;
}

TEST(AutoHeightScale, ChainsWalkableLevelsAndFlagsObstacles) {
  const ElevationMap map = testMap();
  const ColourScale s = autoHeightScale(map);
  EXPECT_FLOAT_EQ(s.min, 0.0);
  EXPECT_FLOAT_EQ(s.max, 0.08f);
  EXPECT_FLOAT_EQ(s.obstacleAbove, 0.08f);
  // A ditch: the most extended level is 0, the chain goes down to -0.2; the 0.3 m crate is not on
  // it.
  ElevationMap ditch(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.1, 0.0f);
  ditch.set({0, 0}, -0.1f);
  ditch.set({1, 0}, -0.2f);
  ditch.set({2, 0}, 0.3f);
  const ColourScale d = autoHeightScale(ditch);
  EXPECT_FLOAT_EQ(d.min, -0.2f);
  EXPECT_FLOAT_EQ(d.max, 0.0f);
  EXPECT_FLOAT_EQ(d.obstacleAbove, 0.0f);
  // No obstacle class when nothing is out of step.
  ElevationMap flat(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.1, 0.0f);
  EXPECT_TRUE(std::isnan(autoHeightScale(flat).obstacleAbove));
}

TEST(MapPainter, LayoutAndPixelMapping) {
  const MapPainter p(Bounds{Vec2(0, 0), Vec2(2, 1)}, fixedLayout());
  EXPECT_EQ(p.width(), 10 + 200 + 10 + 180);
  EXPECT_EQ(p.height(), 10 + 30 + 100 + 40 + 10);
  EXPECT_DOUBLE_EQ(p.pixelsPerMetre(), 100.0);
  // y up: the world's top-left corner is the map area's top-left pixel.
  EXPECT_TRUE(p.toPixel(Vec2(0, 1)).isApprox(Eigen::Vector2d(10, 40)));
  EXPECT_TRUE(p.toPixel(Vec2(2, 0)).isApprox(Eigen::Vector2d(210, 140)));
  PainterOptions automatic;
  automatic.targetMapPixels = 500;
  EXPECT_DOUBLE_EQ(MapPainter(Bounds{Vec2(0, 0), Vec2(5, 2)}, automatic).pixelsPerMetre(), 100.0);
  EXPECT_THROW(MapPainter(Bounds{Vec2(0, 0), Vec2(0, 2)}), InputError);
}

TEST(MapPainter, PngHasTheExpectedSizeAndColours) {
  const ElevationMap map = testMap();
  MapPainter p(map.bounds(), fixedLayout());
  p.drawElevation(map);
  p.drawGoal(GoalRegion{Vec2(1.0, 0.85), 0.1});
  p.drawFootstep(Footstep{Foot::Left, Vec3(0.3, 0.85, 0.08), 0.0}, FootGeometry{}, {},
                 FootStyle{1.0, 1.0, false});
  p.drawFootstep(Footstep{Foot::Right, Vec3(1.6, 0.85, 0.08), 0.0}, FootGeometry{}, {},
                 FootStyle{1.0, 1.0, false});
  p.setTitle("test");
  const fs::path file = tempFile("painter.png");
  p.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), p.width());
  EXPECT_EQ(png.height(), p.height());
  const auto at = [&](double x, double y) {
    const Eigen::Vector2d q = p.toPixel(Vec2(x, y));
    return png.at(q.x(), q.y());
  };
  const ColourScale s = autoHeightScale(map);
  EXPECT_TRUE(near(at(0.35, 0.35), palette::kHole));
  EXPECT_TRUE(near(at(0.95, 0.35), palette::kObstacle));
  EXPECT_TRUE(near(at(0.1, 0.1), viridis(s.colourLow)));  // ground at 0: bottom of the scale
  EXPECT_TRUE(near(at(1.9, 0.9), viridis(1.0)));          // ground at 0.08: top of the scale
  // Unknown cells alternate between the two hatch colours.
  const Rgba u = at(1.55, 0.35);
  EXPECT_TRUE(near(u, palette::kUnknown) || near(u, palette::kUnknownHatch));
  EXPECT_TRUE(near(at(1.0, 0.85), palette::kGoal));  // the goal's centre cross
  EXPECT_TRUE(near(at(0.3, 0.85), palette::kLeftFoot));
  EXPECT_TRUE(near(at(1.6, 0.85), palette::kRightFoot));
  EXPECT_TRUE(near(png.at(2, 2), palette::kPaper));  // outside the map: paper
  // The hillshade darkens the low side of the 0.08 m step, seen from the north-west light.
  EXPECT_FALSE(near(at(0.1, 0.69), viridis(s.colourLow)));
}

TEST(MapPainter, ScalarLayer) {
  ElevationMap map(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.1, 0.0f);
  map.set({0, 0}, ElevationMap::kHole);
  Eigen::MatrixXf layer = Eigen::MatrixXf::Constant(map.cellsX(), map.cellsY(), 0.5f);
  layer(9, 9) = 1.0f;
  ColourScale s;
  s.min = 0.0;
  s.max = 1.0;
  s.colourLow = 0.0;
  MapPainter p(map.bounds(), fixedLayout());
  p.drawScalarLayer(map, layer, s);
  const fs::path file = tempFile("layer.png");
  p.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  const auto at = [&](double x, double y) {
    const Eigen::Vector2d q = p.toPixel(Vec2(x, y));
    return png.at(q.x(), q.y());
  };
  EXPECT_TRUE(near(at(0.05, 0.05), palette::kHole));
  EXPECT_TRUE(near(at(0.5, 0.5), viridis(0.5)));
  EXPECT_TRUE(near(at(0.95, 0.95), viridis(1.0)));
  EXPECT_THROW(p.drawScalarLayer(map, Eigen::MatrixXf::Zero(3, 3), s), std::invalid_argument);
}

TEST(MapPainter, SvgAndBadExtension) {
  const ElevationMap map = testMap();
  MapPainter p(map.bounds(), fixedLayout());
  p.drawElevation(map);
  p.drawPolyline({Vec2(0, 0), Vec2(1, 1), Vec2(2, 0)}, palette::kInk, 2.0, 4.0);
  p.drawCircle(Vec2(1, 0.5), 0.2, palette::kInk);
  p.drawText(Vec2(1, 0.5), "hello");
  const fs::path file = tempFile("painter.svg");
  p.save(file.string());
  std::ifstream in(file);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_THROW(p.save(tempFile("painter.jpg").string()), InputError);
  EXPECT_THROW(p.save("/nonexistent-dir/x.png"), InputError);
}

TEST(MapPainter, LegendEntriesAreUnique) {
  MapPainter p(Bounds{Vec2(0, 0), Vec2(1, 1)}, fixedLayout());
  p.drawFootsteps(
      {Footstep{Foot::Left, Vec3(0.5, 0.6, 0), 0}, Footstep{Foot::Right, Vec3(0.5, 0.4, 0), 0},
       Footstep{Foot::Left, Vec3(0.7, 0.6, 0), 0}},
      FootGeometry{}, true);
  p.addLegendEntry({Swatch::Line, palette::kInk, "CoM path"});
  p.addLegendEntry({Swatch::Line, palette::kGoal, "CoM path"});
  ASSERT_EQ(p.legend().size(), 3u);
  EXPECT_EQ(p.legend()[2].label, "CoM path");
  EXPECT_EQ(p.legend()[2].colour, palette::kInk);
}

}  // namespace
}  // namespace wos::viz
