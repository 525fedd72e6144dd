#include "wos/viz/gait_figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "wos/core/error.hpp"

namespace wos::viz {
namespace {

// Time, CoM, ZMP and box samples split by axis.
struct Columns {
  std::vector<double> t;
  std::array<std::vector<double>, 3> com, zmp, boxLo, boxHi;
};

Columns columnsOf(const GaitRecord& g) {
  Columns c;
  const std::size_t n = g.samples.size();
  c.t.reserve(n);
  for (int a = 0; a < 3; ++a)
    for (auto* v : {&c.com[a], &c.zmp[a], &c.boxLo[a], &c.boxHi[a]}) v->reserve(n);
  const Vec3& d = g.params.boxSize;
  for (const gait::GaitSample& s : g.samples) {
    c.t.push_back(s.t);
    const Vec2 half = axisAlignedHalfExtent(s.box.yaw, d.x(), d.y());
    const Vec3 h(half.x(), half.y(), 0.5 * d.z());
    for (int a = 0; a < 3; ++a) {
      c.com[a].push_back(s.com(a));
      c.zmp[a].push_back(s.zmp(a));
      c.boxLo[a].push_back(s.box.center(a) - h(a));
      c.boxHi[a].push_back(s.box.center(a) + h(a));
    }
  }
  return c;
}

// The world rectangle covering the footsteps (with their soles) and the CoM and ZMP paths.
Bounds extentOf(const GaitRecord& g, double margin) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const double r = 0.5 * std::hypot(g.params.footprint.length, g.params.footprint.width);
  const auto add = [&](const Vec2& p, double pad) {
    lo = lo.cwiseMin(p - Vec2::Constant(pad));
    hi = hi.cwiseMax(p + Vec2::Constant(pad));
  };
  for (const Footstep& f : g.plan.footsteps) add(f.xy(), r);
  for (const gait::GaitSample& s : g.samples) {
    add(s.com.head<2>(), 0.0);
    add(s.zmp.head<2>(), 0.0);
  }
  if (!(lo.x() <= hi.x())) return Bounds{Vec2(-1, -1), Vec2(1, 1)};
  return Bounds{lo - Vec2::Constant(margin), hi + Vec2::Constant(margin)};
}

std::vector<Vec2> pathOf(const GaitRecord& g, bool com) {
  std::vector<Vec2> p;
  p.reserve(g.samples.size());
  for (const gait::GaitSample& s : g.samples) p.push_back((com ? s.com : s.zmp).head<2>());
  return p;
}

// Height of a MapPainter's decorations around its map area [px].
double painterChrome(const PainterOptions& o) {
  return 2.0 * o.margin + o.titleHeight + o.footerHeight;
}

}  // namespace

GaitRecord recordGait(const FootstepPlan& plan, const gait::GaitParams& params) {
  GaitRecord r;
  r.plan = plan;
  r.params = params;
  gait::GaitGenerator gen(plan, params);
  r.firstStepTime = gen.firstStepTime();
  r.samples.reserve(
      static_cast<std::size_t>(std::ceil((gen.restTime() + params.settleDuration) / params.delta)) +
      2);
  while (!gen.finished()) r.samples.push_back(gen.step());
  return r;
}

Vec2 axisAlignedHalfExtent(double yaw, double sx, double sy) {
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  return {0.5 * (c * sx + s * sy), 0.5 * (s * sx + c * sy)};
}

ChartOptions defaultGaitChartOptions() {
  ChartOptions o;
  o.width = 1000;
  o.panelHeight = 180;
  o.legendWidth = 190;
  return o;
}

TimeSeriesChart gaitChart(const GaitRecord& g, const GaitFigureOptions& options) {
  TimeSeriesChart chart(options.chart);
  const Columns c = columnsOf(g);
  static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Panel& p = chart.addPanel(fmt::format("{} [m]", kAxis[a]));
    p.setAutoRange(0.1);
    p.addBand("moving box", c.t, c.boxLo[a], c.boxHi[a], gait_palette::kBox,
              gait_palette::kBoxEdge);
    p.addSeries("CoM", c.t, c.com[a], LineStyle::solid(gait_palette::kCom, 1.8));
    p.addSeries("ZMP", c.t, c.zmp[a], LineStyle::solid(gait_palette::kZmp, 1.4));
  }
  const std::size_t n = g.plan.stepCount();
  for (std::size_t j = 1; j <= n; ++j) {
    const double ts = g.firstStepTime + g.plan.startTime(j);
    chart.addMarker(ts, std::to_string(j));
    if (options.shadeSingleSupport) {
      TimeSpan span;
      span.t0 = ts;
      span.t1 = ts + g.plan.steps[j - 1].singleSupportDuration;
      span.fill = gait_palette::kSingleSupport;
      span.label = "single support";
      chart.addSpan(span);
    }
  }
  if (n > 0) {
    Marker end;
    end.t = g.firstStepTime + g.plan.duration();
    end.label = "end";
    end.dashed = false;
    chart.addMarker(end);
  }
  chart.setMarkerLegend("step start (number)");
  if (!g.samples.empty()) chart.setTimeRange(g.samples.front().t, g.samples.back().t);
  const Vec3& d = g.params.boxSize;
  const double comHeight = kGravity / (g.params.eta * g.params.eta);
  chart.setCaption(fmt::format(
      "CoM and ZMP of the IS-MPC gait, every {:g} ms. x and y: the band is the moving box's "
      "axis-aligned extent in world x and y, computed from its centre, yaw \u03b8 and size "
      "(dx, dy) = ({:g}, {:g}) m as centre \u00b1 (|cos \u03b8| dx/2 + |sin \u03b8| dy/2, "
      "|sin \u03b8| dx/2 + |cos \u03b8| dy/2); the box itself turns with the feet. z: the band "
      "is the box of Eq. (19), centre z \u00b1 dz/2 (dz = {:g} m), the centre at the support "
      "sole's height; at rest the CoM is g/\u03b7\u00b2 = {:.3f} m above the ZMP. Dashed lines: "
      "step starts (step number above the panels); shaded: single support; solid line: end of "
      "the last step.",
      1000.0 * g.params.delta, d.x(), d.y(), d.z(), comHeight));
  return chart;
}

MapPainter gaitTopView(const GaitRecord& g, const GaitFigureOptions& options,
                       const Scenario* scenario, const ElevationMap* map, double pixelsPerMetre) {
  PainterOptions layout = options.map;
  if (pixelsPerMetre > 0) layout.pixelsPerMetre = pixelsPerMetre;
  const bool withMap = scenario != nullptr && map != nullptr;
  MapPainter p = [&]() {
    if (!withMap) return MapPainter(extentOf(g, options.blankMargin), layout);
    ScenarioPictureOptions so;
    so.layout = layout;
    so.showStart = false;
    return paintScenario(*scenario, *map, so);
  }();
  if (withMap) {
    p.setTitle("top view: " + (scenario->name.empty() ? std::string("scenario") : scenario->name));
  } else {
    // A blank plane: a light metric grid.
    const Bounds b = extentOf(g, options.blankMargin);
    const double s = std::min(niceTicks(b.min.x(), b.max.x(), 10).step,
                              niceTicks(b.min.y(), b.max.y(), 10).step);
    const Rgba grid{0.88, 0.88, 0.90, 1.0};
    for (double x = std::ceil(b.min.x() / s) * s; x <= b.max.x(); x += s)
      p.drawSegment(Vec2(x, b.min.y()), Vec2(x, b.max.y()), grid, 1.0);
    for (double y = std::ceil(b.min.y() / s) * s; y <= b.max.y(); y += s)
      p.drawSegment(Vec2(b.min.x(), y), Vec2(b.max.x(), y), grid, 1.0);
    p.setTitle("top view");
    p.setSubtitle(fmt::format("no map; grid lines every {:g} m", s));
  }
  FootStyle style;
  style.fillAlpha = 0.8;
  p.drawFootsteps(g.plan.footsteps, g.params.footprint, false, style);
  // Each path over a light halo, so that it reads on dark and light map colours alike.
  const Rgba halo = palette::kPaper.withAlpha(0.75);
  const std::vector<Vec2> zmp = pathOf(g, false), com = pathOf(g, true);
  p.drawPolyline(zmp, halo, 4.0);
  p.drawPolyline(zmp, gait_palette::kZmp, 1.6);
  p.drawPolyline(com, halo, 4.5);
  p.drawPolyline(com, gait_palette::kCom, 2.0);
  // Footstep numbers last, over a light halo, so that the paths do not hide them.
  if (options.numberFootsteps) {
    const double size = std::clamp(0.8 * g.params.footprint.width * p.pixelsPerMetre(), 7.0, 14.0);
    const double px = 1.0 / p.pixelsPerMetre();
    for (std::size_t i = 0; i < g.plan.footsteps.size(); ++i) {
      const Vec2 at = g.plan.footsteps[i].xy();
      const std::string label = std::to_string(i + 1);
      for (const Vec2& d : {Vec2(-1, 0), Vec2(1, 0), Vec2(0, -1), Vec2(0, 1), Vec2(-1, -1),
                            Vec2(1, 1), Vec2(-1, 1), Vec2(1, -1)})
        p.drawText(at + 1.2 * px * d, label, palette::kPaper, size);
      p.drawText(at, label, palette::kInk, size);
    }
  }
  p.addLegendEntry({Swatch::Line, gait_palette::kCom, "CoM path"});
  p.addLegendEntry({Swatch::Line, gait_palette::kZmp, "ZMP path"});
  return p;
}

Figure paintGait(const GaitRecord& g, const GaitFigureOptions& options, const Scenario* scenario,
                 const ElevationMap* map) {
  if (g.samples.empty()) throw InputError("", "gait", "no samples to draw");
  TimeSeriesChart chart = gaitChart(g, options);
  const bool withMap = scenario != nullptr && map != nullptr;
  const Bounds view = withMap ? map->bounds() : extentOf(g, options.blankMargin);
  const double vw = view.max.x() - view.min.x(), vh = view.max.y() - view.min.y();
  const PainterOptions& lo = options.map;
  // Beside: the map area as tall as the chart; below: as wide as the chart's plots.
  const double ppmBeside = std::max(1.0, (chart.height() - painterChrome(lo)) / vh);
  const double ppmBelow = std::max(1.0, (chart.width() - 2.0 * lo.margin - lo.legendWidth) / vw);
  const bool beside = options.mapBeside.value_or(ppmBeside * vw <= 1.1 * chart.width());
  double ppm = beside ? ppmBeside : ppmBelow;
  // Never taller than 1000 px nor wider than 2000 px of map.
  ppm = std::min({ppm, 1000.0 / vh, 2000.0 / vw});
  Figure fig(beside ? Figure::Layout::Row : Figure::Layout::Column);
  fig.setTitle(options.title);
  fig.setSubtitle(options.subtitle);
  fig.add(std::move(chart));
  fig.add(gaitTopView(g, options, scenario, map, ppm));
  return fig;
}

}  // namespace wos::viz
