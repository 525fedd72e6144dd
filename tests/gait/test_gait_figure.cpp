// The gait picture (issue 4): the generator run on small hand-made plans, drawn to PNG and SVG.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "plan_builder.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/gait_figure.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos::viz {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path tempFile(const std::string& name) {
  return test::tempFile("wos_test_gait_figure", name);
}

using test::Png;

::testing::AssertionResult near(const Rgba& got, const Rgba& want, double tol = 0.08) {
  return test::near(got, want, tol);
}

TEST(GaitFigure, AxisAlignedExtentOfATurnedBox) {
  EXPECT_TRUE(axisAlignedHalfExtent(0.0, 0.04, 0.02).isApprox(Vec2(0.02, 0.01)));
  EXPECT_TRUE(axisAlignedHalfExtent(0.5 * kPi, 0.04, 0.02).isApprox(Vec2(0.01, 0.02)));
  EXPECT_TRUE(axisAlignedHalfExtent(-kPi, 0.04, 0.02).isApprox(Vec2(0.02, 0.01)));
  const double r = 0.05 * std::sqrt(0.5);
  EXPECT_TRUE(axisAlignedHalfExtent(0.25 * kPi, 0.05, 0.05).isApprox(Vec2(r, r)));
}

TEST(GaitFigure, ChartHoldsCoMZmpAndTheBoxBandAndStepMarkers) {
  // A turning walk, so that the band is the extent of a rotated box.
  const FootstepPlan plan = gait::test::turningPlan(6, 0.15, 0.25);
  const GaitRecord g = recordGait(plan);
  ASSERT_FALSE(g.samples.empty());
  EXPECT_DOUBLE_EQ(g.samples.front().t, 0.0);
  EXPECT_GT(g.firstStepTime, 0.0);
  const TimeSeriesChart chart = gaitChart(g);
  ASSERT_EQ(chart.panelCount(), 3u);
  EXPECT_EQ(chart.panel(0).yLabel(), "x [m]");
  EXPECT_EQ(chart.panel(2).yLabel(), "z [m]");
  EXPECT_EQ(chart.timeRange(), std::make_pair(g.samples.front().t, g.samples.back().t));
  for (std::size_t a = 0; a < 3; ++a) {
    const Panel& p = chart.panel(a);
    ASSERT_EQ(p.bands().size(), 1u);
    ASSERT_EQ(p.series().size(), 2u);
    const Band& box = p.bands()[0];
    const Series& zmp = p.series()[1];
    ASSERT_EQ(box.t.size(), g.samples.size());
    for (std::size_t k = 0; k < g.samples.size(); ++k) {
      const gait::GaitSample& s = g.samples[k];
      // The band is centred on the box; the ZMP, inside the turned box, is inside its extent.
      EXPECT_NEAR(0.5 * (box.lower[k] + box.upper[k]), s.box.center(static_cast<int>(a)), 1e-12);
      EXPECT_GE(zmp.v[k], box.lower[k] - 1e-6);
      EXPECT_LE(zmp.v[k], box.upper[k] + 1e-6);
    }
  }
  // In z the band is the box of Eq. (19): centre -+ d~z/2.
  const Band& z = chart.panel(2).bands()[0];
  EXPECT_NEAR(z.upper[0] - z.lower[0], g.params.boxSize.z(), 1e-12);
}

TEST(GaitFigure, BlankTopViewPictureHasTheExpectedSize) {
  const FootstepPlan plan = gait::test::stairsPlan(3, 0.08);
  const GaitRecord g = recordGait(plan);
  GaitFigureOptions o;
  o.subtitle = "stairs, hand-made plan";
  const Figure fig = paintGait(g, o);
  ASSERT_EQ(fig.size(), 2u);
  const int cw = fig.child(0).width(), mw = fig.child(1).width();
  const int ch = fig.child(0).height(), mh = fig.child(1).height();
  const bool row = fig.childOrigin(1).second == fig.childOrigin(0).second;
  if (row) {
    EXPECT_EQ(fig.width(), cw + 8 + mw);
    EXPECT_EQ(fig.height(), 44 + std::max(ch, mh));
  } else {
    EXPECT_EQ(fig.width(), std::max(cw, mw));
    EXPECT_EQ(fig.height(), 44 + ch + 8 + mh);
  }
  const fs::path file = tempFile("stairs_gait.png");
  fs::remove(file);
  fig.save(file.string());
  ASSERT_TRUE(fs::exists(file));
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), fig.width());
  EXPECT_EQ(png.height(), fig.height());
  EXPECT_GT(fs::file_size(file), 20000u);  // not a blank picture

  const fs::path svg = tempFile("stairs_gait.svg");
  fig.save(svg.string());
  EXPECT_GT(fs::file_size(svg), 20000u);
}

TEST(GaitFigure, TopViewOverAScenarioMapShowsTheCoMPath) {
  const Scenario s = loadScenario(std::string(WOS_SOURCE_DIR) + "/data/scenarios/rod.yaml");
  const ElevationMap map = buildElevationMap(s);
  const Stance start = initialStance(s, map);
  const double yaw = start.support.theta;
  // Straight ahead from the start stance, on the map.
  FootstepPlan plan =
      gait::test::makePlan({{0.15}, {0.2}, {0.2}, {0.0}}, 0.06, yaw, start.midpoint());
  const GaitRecord g = recordGait(plan);
  GaitFigureOptions o;
  o.mapBeside = true;
  const Figure fig = paintGait(g, o, &s, &map);
  const fs::path file = tempFile("rod_gait.png");
  fig.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), fig.width());
  EXPECT_EQ(png.height(), fig.height());
  // The beside layout scales the map so that the top view is as tall as the chart.
  EXPECT_LE(std::abs(fig.child(1).height() - fig.child(0).height()), 2);

  // A CoM sample far from every footstep centre (no footstep number there) is drawn in the
  // CoM colour at its place in the top view.
  const auto& view = dynamic_cast<const MapPainter&>(fig.child(1));
  double best = -1.0;
  Vec2 at = Vec2::Zero();
  for (const gait::GaitSample& smp : g.samples) {
    double d = std::numeric_limits<double>::infinity();
    for (const Footstep& f : plan.footsteps) d = std::min(d, (f.xy() - smp.com.head<2>()).norm());
    if (d > best) {
      best = d;
      at = smp.com.head<2>();
    }
  }
  const Eigen::Vector2d q = view.toPixel(at);
  const auto [ox, oy] = fig.childOrigin(1);
  EXPECT_TRUE(near(png.at(ox + q.x(), oy + q.y()), gait_palette::kCom));
}

}  // namespace
}  // namespace wos::viz
