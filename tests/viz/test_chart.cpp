// Tests of the time-series chart, the Drawable save path and Figure composition.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include "wos/core/error.hpp"
#include "wos/viz/chart.hpp"
#include "wos/viz/figure.hpp"
#include "wos/viz/map_painter.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos::viz {
namespace {

namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  return test::tempFile("wos_test_chart", name);
}

using test::Png;

::testing::AssertionResult near(const Rgba& got, const Rgba& want, double tol = 3.0 / 255.0) {
  return test::near(got, want, tol);
}

bool isNice(double step) {
  const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  const double m = step / p;
  return std::abs(m - 1.0) < 1e-9 || std::abs(m - 2.0) < 1e-9 || std::abs(m - 5.0) < 1e-9;
}

// The nice step just below `step` (5 -> 2 -> 1 -> 0.5 ...).
double smallerNice(double step) {
  const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  const double m = std::round(step / p);
  return m == 5.0 ? 2.0 * p : m == 2.0 ? p : 0.5 * p;
}

TEST(NiceTicks, KnownRanges) {
  Ticks t = niceTicks(0.0, 1.0, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  ASSERT_EQ(t.values.size(), 6u);
  for (std::size_t i = 0; i < t.values.size(); ++i) EXPECT_NEAR(t.values[i], 0.2 * i, 1e-12);

  t = niceTicks(-0.37, 1.23, 4);  // raw step 0.4 -> 0.5
  EXPECT_DOUBLE_EQ(t.step, 0.5);
  EXPECT_EQ(t.values, (std::vector<double>{0.0, 0.5, 1.0}));

  t = niceTicks(0.0012, 0.0047, 5);  // raw 0.0007 -> 0.001
  EXPECT_DOUBLE_EQ(t.step, 0.001);
  ASSERT_EQ(t.values.size(), 3u);
  EXPECT_NEAR(t.values[0], 0.002, 1e-15);
  EXPECT_NEAR(t.values[2], 0.004, 1e-15);

  t = niceTicks(-3.0, 3.0, 3);  // exactly 2: the bounds are ticks of step 2
  EXPECT_DOUBLE_EQ(t.step, 2.0);
  EXPECT_EQ(t.values, (std::vector<double>{-2.0, 0.0, 2.0}));

  t = niceTicks(0.0, 12.5, 5);  // raw 2.5 -> 5, the bounds included
  EXPECT_DOUBLE_EQ(t.step, 5.0);
  EXPECT_EQ(t.values, (std::vector<double>{0.0, 5.0, 10.0}));

  t = niceTicks(1200.0, 9100.0, 4);
  EXPECT_DOUBLE_EQ(t.step, 2000.0);
  EXPECT_EQ(t.values, (std::vector<double>{2000.0, 4000.0, 6000.0, 8000.0}));

  // A range crossing zero with a step that does not divide the bounds: 0 is exactly 0.
  t = niceTicks(-0.3, 0.3, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.1);
  bool zero = false;
  for (double v : t.values) zero |= v == 0.0 && !std::signbit(v);
  EXPECT_TRUE(zero);
}

TEST(NiceTicks, PropertiesOnRandomRanges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(-1e3, 1e3), logSpan(-4.0, 4.0);
  std::uniform_int_distribution<int> count(1, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    const double span = std::pow(10.0, logSpan(rng));
    const double lo = centre(rng) * span, hi = lo + span;
    const int n = count(rng);
    const Ticks t = niceTicks(lo, hi, n);
    ASSERT_TRUE(isNice(t.step)) << t.step;
    // At most n intervals over the range, and the next smaller nice step would give more.
    EXPECT_LE(span / t.step, n * (1.0 + 1e-9));
    EXPECT_GT(span / smallerNice(t.step), n * (1.0 - 1e-9));
    // Every multiple of the step inside the range, nothing outside.
    const double tol = 1e-9 * t.step;
    for (double v : t.values) {
      EXPECT_GE(v, lo - tol);
      EXPECT_LE(v, hi + tol);
      EXPECT_NEAR(std::remainder(v, t.step), 0.0, 1e-6 * t.step);
    }
    const double expected = std::floor(hi / t.step + 1e-9) - std::ceil(lo / t.step - 1e-9) + 1;
    EXPECT_EQ(static_cast<double>(t.values.size()), expected);
    for (std::size_t i = 1; i < t.values.size(); ++i)
      EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, 1e-6 * t.step);
  }
}

TEST(NiceTicks, HugeValuesWithATinySpan) {
  // lo / step near 1e16: no integer overflow, the count stays bounded.
  const Ticks t = niceTicks(1.0e12, 1.0e12 + 1.0e-3, 5);
  EXPECT_DOUBLE_EQ(t.step, 2.0e-4);
  EXPECT_GE(t.values.size(), 4u);
  EXPECT_LE(t.values.size(), 6u);
}

TEST(NiceTicks, RejectsBadRanges) {
  EXPECT_THROW(niceTicks(1.0, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(niceTicks(2.0, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(niceTicks(0.0, std::numeric_limits<double>::infinity(), 5), std::invalid_argument);
  EXPECT_THROW(niceTicks(std::nan(""), 1.0, 5), std::invalid_argument);
  EXPECT_THROW(niceTicks(0.0, 1.0, 0), std::invalid_argument);
}

TEST(FormatTick, DecimalsFollowTheStep) {
  EXPECT_EQ(formatTick(0.15, 0.05), "0.15");
  EXPECT_EQ(formatTick(14.0, 2.0), "14");
  EXPECT_EQ(formatTick(2.5, 0.5), "2.5");
  EXPECT_EQ(formatTick(0.2, 0.1), "0.2");
  EXPECT_EQ(formatTick(1000.0, 500.0), "1000");
  EXPECT_EQ(formatTick(0.004, 0.001), "0.004");
  EXPECT_EQ(formatTick(-1.5, 0.5), "-1.5");
  EXPECT_EQ(formatTick(-0.0, 0.1), "0.0");
  EXPECT_EQ(formatTick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(formatTick(-0.2, 1.0), "0");
}

TEST(Panel, AutomaticAndFixedRanges) {
  Panel p("v [m]");
  EXPECT_EQ(p.yRange(), std::make_pair(0.0, 1.0));  // no data
  p.addSeries("a", {0.0, 1.0, 2.0}, {1.0, 3.0, std::nan("")});
  auto [lo, hi] = p.yRange();
  EXPECT_DOUBLE_EQ(lo, 1.0 - 0.1);  // 5% of the span 2 on each side, NaN ignored
  EXPECT_DOUBLE_EQ(hi, 3.0 + 0.1);
  p.addBand("b", {0.0, 1.0}, {-1.0, 0.0}, {0.0, 0.5}, Rgba{0, 1, 0, 0.3});
  std::tie(lo, hi) = p.yRange();
  EXPECT_DOUBLE_EQ(lo, -1.0 - 0.2);
  EXPECT_DOUBLE_EQ(hi, 3.0 + 0.2);
  p.setYRange(-5.0, 5.0);
  EXPECT_EQ(p.yRange(), std::make_pair(-5.0, 5.0));
  // A flat series gets the minimum span, centred on it.
  Panel flat;
  flat.setAutoRange(0.2);
  flat.addSeries("", {0.0, 1.0}, {0.7, 0.7});
  std::tie(lo, hi) = flat.yRange();
  EXPECT_NEAR(lo, 0.6 - 0.01, 1e-12);
  EXPECT_NEAR(hi, 0.8 + 0.01, 1e-12);
  // includeZero stretches the range to zero without padding below it.
  Panel positive;
  positive.setAutoRange(0.0, true);
  positive.addSeries("", {0.0, 1.0}, {2.0, 4.0});
  EXPECT_DOUBLE_EQ(positive.yRange().first, 0.0);
  EXPECT_DOUBLE_EQ(positive.yRange().second, 4.2);
  EXPECT_EQ(positive.timeExtent(), std::make_optional(std::make_pair(0.0, 1.0)));
}

TEST(Panel, RejectsInconsistentData) {
  Panel p;
  EXPECT_THROW(p.addSeries("a", {0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(p.addBand("b", {0.0, 1.0}, {0.0, 1.0}, {1.0}, Rgba{}), std::invalid_argument);
  EXPECT_THROW(p.setYRange(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(p.setHeightWeight(0.0), std::invalid_argument);
  // Colours not given are taken from the categorical palette in order.
  p.addSeries("a", {0.0}, {0.0});
  p.addSeries("b", {0.0}, {0.0});
  EXPECT_EQ(p.series()[0].style.colour, categorical(0));
  EXPECT_EQ(p.series()[1].style.colour, categorical(1));
}

ChartOptions plainLayout() {
  ChartOptions o;
  o.width = 600;
  o.panelHeight = 200;
  o.legendWidth = 0;
  return o;
}

TEST(TimeSeriesChart, LayoutAndPixelMapping) {
  TimeSeriesChart c(plainLayout());
  c.addPanel("a [m]").setYRange(0.0, 1.0);
  c.addPanel("b [m]", 0.5).setYRange(-1.0, 1.0);
  c.setTimeRange(0.0, 10.0);
  const PixelRect a = c.plotArea(0), b = c.plotArea(1);
  EXPECT_EQ(a.x, 14 + 74);
  EXPECT_EQ(a.w, 600 - 88 - 14);
  EXPECT_EQ(a.h, 200);
  EXPECT_EQ(b.h, 100);
  EXPECT_EQ(b.y, a.y + a.h + 16);
  EXPECT_TRUE(c.toPixel(0, 0.0, 1.0).isApprox(Eigen::Vector2d(a.x, a.y)));
  EXPECT_TRUE(c.toPixel(0, 10.0, 0.0).isApprox(Eigen::Vector2d(a.x + a.w, a.y + a.h)));
  EXPECT_TRUE(c.toPixel(1, 5.0, 0.0).isApprox(Eigen::Vector2d(a.x + a.w / 2, b.y + b.h / 2)));
  EXPECT_THROW(c.plotArea(2), std::out_of_range);
  // The caption adds lines at the bottom; a long one wraps.
  const int h0 = c.height();
  c.setCaption("one line");
  const int h1 = c.height();
  EXPECT_GT(h1, h0);
  c.setCaption(std::string(40, 'w') + " " + std::string(40, 'w') + " " + std::string(40, 'w'));
  EXPECT_GT(c.height(), h1);
  EXPECT_THROW(TimeSeriesChart(ChartOptions{.width = 100}), std::invalid_argument);
}

TEST(TimeSeriesChart, SeriesBandsAndMarkersLandOnTheirPixels) {
  TimeSeriesChart c(plainLayout());
  c.setTitle("pixels");
  const Rgba red{0.9, 0.1, 0.1, 1.0}, green{0.1, 0.7, 0.2, 1.0}, blue{0.1, 0.2, 0.9, 1.0};
  Panel& p = c.addPanel("v [m]");
  p.setYRange(0.0, 1.0);
  p.addBand("band", {0.0, 10.0}, {0.1, 0.1}, {0.3, 0.3}, green);
  // A thick horizontal line with a gap (NaN) between t = 4 and t = 6, and a rising diagonal.
  p.addSeries("flat", {0.0, 4.0, 5.0, 6.0, 10.0}, {0.66, 0.66, std::nan(""), 0.66, 0.66},
              LineStyle::solid(red, 6.0));
  p.addSeries("diagonal", {0.0, 10.0}, {0.0, 1.0}, LineStyle::solid(blue, 4.0));
  Marker m;
  m.t = 7.55;
  m.colour = blue;
  m.dashed = false;
  c.addMarker(m);
  const fs::path file = tempFile("pixels.png");
  c.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), c.width());
  EXPECT_EQ(png.height(), c.height());
  const auto at = [&](double t, double v) {
    const Eigen::Vector2d q = c.toPixel(0, t, v);
    return png.at(q.x(), q.y());
  };
  EXPECT_TRUE(near(at(2.3, 0.66), red));
  EXPECT_TRUE(near(at(8.7, 0.66), red));
  EXPECT_TRUE(near(at(5.0, 0.66), palette::kPaper));  // the gap
  EXPECT_TRUE(near(at(5.3, 0.2), green));             // inside the band
  EXPECT_TRUE(near(at(5.3, 0.87), palette::kPaper));  // nothing drawn there
  EXPECT_TRUE(near(at(3.3, 0.33), blue));             // on the diagonal
  EXPECT_TRUE(near(at(8.2, 0.82), blue));
  // The marker is a one-pixel column at its time.
  const Eigen::Vector2d q = c.toPixel(0, 7.55, 0.7);
  EXPECT_TRUE(near(png.at(std::round(q.x()), q.y()), blue));
  EXPECT_FALSE(near(png.at(std::round(q.x()) + 2, q.y()), blue));
}

TEST(TimeSeriesChart, DecimationKeepsASingleSpike) {
  // 200,000 samples, far more than pixel columns: one sample at 1.0 must still be drawn.
  const int n = 200000;
  std::vector<double> t(n), v(n, 0.1);
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = 10.0 * i / (n - 1);
  v[n / 2 + 17] = 0.9;
  TimeSeriesChart c(plainLayout());
  c.addPanel("v").setYRange(0.0, 1.0);
  const Rgba red{0.9, 0.1, 0.1, 1.0};
  c.panel(0).addSeries("noisy", t, v, LineStyle::solid(red, 3.0));
  const fs::path file = tempFile("spike.png");
  c.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  const double ts = t[static_cast<std::size_t>(n / 2 + 17)];
  const Eigen::Vector2d top = c.toPixel(0, ts, 0.88), base = c.toPixel(0, 2.0, 0.1);
  bool found = false;
  for (int dx = -1; dx <= 1; ++dx) found |= near(png.at(top.x() + dx, top.y()), red, 0.1);
  EXPECT_TRUE(found);
  EXPECT_TRUE(near(png.at(base.x(), base.y()), red));
  // And the SVG holds a path per pixel column, not per sample.
  const fs::path svg = tempFile("spike.svg");
  c.save(svg.string());
  EXPECT_LT(fs::file_size(svg), 400000u);
}

TEST(TimeSeriesChart, WritesSvg) {
  TimeSeriesChart c;
  c.setTitle("svg");
  c.addPanel("x [m]").addSeries("s", {0.0, 1.0, 2.0}, {0.0, 1.0, 0.5});
  c.addMarker(1.0, "1");
  const fs::path file = tempFile("chart.svg");
  fs::remove(file);
  c.save(file.string());
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("width=\"960"), std::string::npos);
  EXPECT_NE(text.find("<path"), std::string::npos);
}

TEST(TimeSeriesChart, BadExtensionIsAnInputError) {
  TimeSeriesChart c;
  c.addPanel("x");
  EXPECT_THROW(c.save(tempFile("chart.jpg").string()), InputError);
  EXPECT_THROW(c.save(tempFile("chart").string()), InputError);
  EXPECT_THROW(c.save("/nonexistent-dir/chart.png"), InputError);
  EXPECT_EQ(pictureFormatOf("A.PNG"), PictureFormat::Png);
  EXPECT_EQ(pictureFormatOf("b.Svg"), PictureFormat::Svg);
  EXPECT_THROW(pictureFormatOf("c.pdf"), InputError);
}

TEST(Figure, ComposesAChartAndAMapView) {
  PainterOptions po;
  po.pixelsPerMetre = 100.0;
  MapPainter map(Bounds{Vec2(0, 0), Vec2(2, 1)}, po);
  TimeSeriesChart chart(plainLayout());
  chart.addPanel("v").setYRange(0.0, 1.0);
  const Rgba red{0.9, 0.1, 0.1, 1.0}, blue{0.1, 0.2, 0.9, 1.0};
  chart.panel(0).addSeries("s", {0.0, 1.0}, {0.5, 0.5}, LineStyle::solid(red, 6.0));
  const int cw = chart.width(), ch = chart.height(), mw = map.width(), mh = map.height();

  FigureOptions fo;
  fo.gap = 10;
  fo.margin = 5;
  Figure fig(Figure::Layout::Row, fo);
  fig.setTitle("figure");
  const TimeSeriesChart& c = fig.add(std::move(chart));
  MapPainter& m = fig.add(std::move(map));
  m.drawDot(Vec2(1.0, 0.5), 8.0, blue);  // still drawable after being added
  EXPECT_EQ(fig.size(), 2u);
  EXPECT_EQ(fig.width(), 5 + cw + 10 + mw + 5);
  EXPECT_EQ(fig.height(), 5 + 44 + std::max(ch, mh) + 5);
  EXPECT_EQ(fig.childOrigin(0), std::make_pair(5, 49));
  EXPECT_EQ(fig.childOrigin(1), std::make_pair(5 + cw + 10, 49));

  const fs::path file = tempFile("figure.png");
  fig.save(file.string());
  const Png png(file);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), fig.width());
  EXPECT_EQ(png.height(), fig.height());
  const Eigen::Vector2d s = c.toPixel(0, 0.5, 0.5), d = m.toPixel(Vec2(1.0, 0.5));
  EXPECT_TRUE(near(png.at(5 + s.x(), 49 + s.y()), red));
  EXPECT_TRUE(near(png.at(5 + cw + 10 + d.x(), 49 + d.y()), blue));

  // A column stacks them; figures nest.
  Figure column(Figure::Layout::Column);
  column.add(std::move(fig));
  EXPECT_EQ(column.height(), column.child(0).height());
  EXPECT_THROW(column.childOrigin(1), std::out_of_range);
}

}  // namespace
}  // namespace wos::viz
