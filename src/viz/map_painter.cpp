#include "wos/viz/map_painter.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "wos/core/error.hpp"
#include "wos/terrain/clearance_map.hpp"

namespace wos::viz {
namespace {

constexpr double kPi = 3.14159265358979323846;

void setColour(cairo_t* cr, const Rgba& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

// Packs a colour as a premultiplied cairo ARGB32 pixel.
std::uint32_t pack(const Rgba& c) {
  const auto ch = [&](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v * c.a, 0.0, 1.0) * 255.0));
  };
  return (static_cast<std::uint32_t>(std::lround(std::clamp(c.a, 0.0, 1.0) * 255.0)) << 24) |
         (ch(c.r) << 16) | (ch(c.g) << 8) | ch(c.b);
}

// A "nice" length (1, 2 or 5 times a power of ten) close to and at most `target`.
double niceLength(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

// Number formatting for ticks: as few decimals as the step needs.
std::string tickLabel(double v, double step) {
  const int decimals =
      step >= 1.0 ? 1
                  : std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)) + 1, 1, 4);
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  return fmt::format("{:.{}f}", v, decimals);
}

}  // namespace

ColourScale autoHeightScale(const ElevationMap& map, double maxStep) {
  // Area (cell count) of every height level.
  std::map<float, long> levels;
  const auto& e = map.elevationLayer();
  for (Eigen::Index i = 0; i < e.size(); ++i)
    if (ElevationMap::isGround(e(i))) ++levels[e(i)];
  ColourScale scale;
  if (levels.empty()) return scale;
  auto best = levels.begin();
  for (auto it = levels.begin(); it != levels.end(); ++it)
    if (it->second > best->second) best = it;
  // Walk up from the most extended level while the next level is within one step.
  auto hi = best;
  for (auto next = std::next(hi); next != levels.end() && next->first - hi->first <= maxStep + 1e-6;
       ++next)
    hi = next;
  scale.min = levels.begin()->first;
  scale.max = hi->first;
  if (std::next(hi) != levels.end()) scale.obstacleAbove = hi->first;
  if (scale.max - scale.min < 1e-6) scale.max = scale.min + 0.1;
  return scale;
}

struct MapPainter::Impl {
  Bounds view;
  PainterOptions opt;
  double ppm = 100.0;
  int mapW = 0, mapH = 0, width = 0, height = 0, mapX = 0, mapY = 0;
  cairo_surface_t* rec = nullptr;
  cairo_t* cr = nullptr;
  std::vector<cairo_surface_t*> images;  // rasters referenced by the recording
  std::optional<ColourScale> bar;
  std::vector<double> ticks;  // colour bar ticks (values)
  std::vector<LegendEntry> legend;
  std::string title, subtitle;

  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (rec) cairo_surface_destroy(rec);
    for (auto* s : images) cairo_surface_destroy(s);
  }

  double px(double x) const { return mapX + (x - view.min.x()) * ppm; }
  double py(double y) const { return mapY + (view.max.y() - y) * ppm; }

  void font(cairo_t* c, double size, bool bold = false) const {
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, size);
  }

  // Draws a raster of one pixel per map cell, colour given per cell.
  template <class ColourOf>
  void raster(const ElevationMap& map, ColourOf&& colourOf) {
    const int nx = map.cellsX(), ny = map.cellsY();
    if (nx <= 0 || ny <= 0) return;
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nx, ny);
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    for (int iy = 0; iy < ny; ++iy) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(ny - 1 - iy) *
                                                              stride);
      for (int ix = 0; ix < nx; ++ix) row[ix] = pack(colourOf(ix, iy));
    }
    cairo_surface_mark_dirty(img);
    images.push_back(img);
    const double s = ppm * map.resolution();
    cairo_save(cr);
    cairo_translate(cr, px(map.origin().x()), py(map.origin().y() + ny * map.resolution()));
    cairo_scale(cr, s, s);
    cairo_set_source_surface(cr, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0, 0, nx, ny);
    cairo_fill(cr);
    cairo_restore(cr);
  }

  // Colour of holes and unknown cells (hatched by diagonal stripes of 3 cells); nullopt if ground.
  static std::optional<Rgba> special(float z, int ix, int iy) {
    if (ElevationMap::isHole(z)) return palette::kHole;
    if (!ElevationMap::isGround(z))
      return ((ix + iy) / 3) % 2 == 0 ? palette::kUnknown : palette::kUnknownHatch;
    return std::nullopt;
  }

  void setBar(const ColourScale& scale, std::vector<double> levels) {
    bar = scale;
    ticks.clear();
    if (!levels.empty() && levels.size() <= 8) {
      ticks = std::move(levels);
    } else {
      const double span = scale.max - scale.min;
      const double step = niceLength(span / 4.0);
      for (double v = std::ceil(scale.min / step - 1e-9) * step; v <= scale.max + 1e-9; v += step)
        ticks.push_back(v);
    }
  }

  void addSpecialEntries(const ElevationMap& map, bool withObstacle, double obstacleAbove) {
    bool hole = false, unknown = false;
    const auto& e = map.elevationLayer();
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      hole |= ElevationMap::isHole(e(i));
      unknown |= std::isnan(e(i));
    }
    if (withObstacle)
      addLegend(
          {Swatch::Fill, palette::kObstacle, fmt::format("obstacle (> {:.2f} m)", obstacleAbove)});
    if (hole) addLegend({Swatch::Fill, palette::kHole, "hole (no ground)"});
    if (unknown) addLegend({Swatch::Hatch, palette::kUnknown, "unknown"});
  }

  void addLegend(const LegendEntry& e) {
    for (const auto& l : legend)
      if (l.label == e.label) return;
    legend.push_back(e);
  }

  void decorate(cairo_t* c) const;
};

MapPainter::MapPainter(const Bounds& view, const PainterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.view = view;
  m.opt = options;
  const double w = view.max.x() - view.min.x(), h = view.max.y() - view.min.y();
  if (!(w > 0) || !(h > 0))
    throw InputError("", "view", "the picture's world rectangle must have positive size",
                     fmt::format("{:g} x {:g} m", w, h));
  m.ppm = options.pixelsPerMetre > 0
              ? options.pixelsPerMetre
              : std::clamp(options.targetMapPixels / std::max(w, h), 10.0, 2000.0);
  m.mapW = static_cast<int>(std::ceil(w * m.ppm));
  m.mapH = static_cast<int>(std::ceil(h * m.ppm));
  if (static_cast<double>(m.mapW) * m.mapH > 1.0e8)
    throw InputError("", "pixels_per_metre", "the picture would exceed 100 megapixels",
                     fmt::format("{:g}", m.ppm));
  m.mapX = options.margin;
  m.mapY = options.margin + options.titleHeight;
  m.width = m.mapX + m.mapW + options.margin + options.legendWidth;
  m.height = m.mapY + m.mapH + options.footerHeight + options.margin;
  cairo_rectangle_t extents{0, 0, static_cast<double>(m.width), static_cast<double>(m.height)};
  m.rec = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents);
  m.cr = cairo_create(m.rec);
  cairo_rectangle(m.cr, m.mapX, m.mapY, m.mapW, m.mapH);
  cairo_clip(m.cr);
  cairo_set_line_join(m.cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(m.cr, CAIRO_LINE_CAP_ROUND);
}

MapPainter::~MapPainter() = default;
MapPainter::MapPainter(MapPainter&&) noexcept = default;
MapPainter& MapPainter::operator=(MapPainter&&) noexcept = default;

int MapPainter::width() const {
  return impl_->width;
}
int MapPainter::height() const {
  return impl_->height;
}
double MapPainter::pixelsPerMetre() const {
  return impl_->ppm;
}
Eigen::Vector2d MapPainter::toPixel(const Vec2& p) const {
  return {impl_->px(p.x()), impl_->py(p.y())};
}

void MapPainter::drawElevation(const ElevationMap& map, const std::optional<ColourScale>& scaleIn) {
  Impl& m = *impl_;
  const ColourScale scale = scaleIn ? *scaleIn : autoHeightScale(map);
  const bool obstacles = !std::isnan(scale.obstacleAbove);
  const double span = std::max(scale.max - scale.min, 1e-9);
  const auto base = [&](float z) {
    if (obstacles && z > scale.obstacleAbove + 1e-6) return palette::kObstacle;
    return viridis(scale.colourLow + (1.0 - scale.colourLow) * (z - scale.min) / span);
  };
  constexpr float kEdge = 1e-3f;  // height difference that counts as a discontinuity [m]
  m.raster(map, [&](int ix, int iy) {
    const float z = map.at({ix, iy});
    if (auto s = Impl::special(z, ix, iy)) return *s;
    Rgba c = base(z);
    // Hillshade with light from the north-west: faces towards it lit, away from it in shadow.
    const auto higherThan = [&](int dx, int dy) {
      const float n = map.at({ix + dx, iy + dy});
      return ElevationMap::isGround(n) ? z - n : 0.0f;
    };
    const float dw = higherThan(-1, 0), dn = higherThan(0, 1), de = higherThan(1, 0),
                ds = higherThan(0, -1);
    if (dw < -kEdge || dn < -kEdge)
      c = c.shaded(0.62);  // in the shadow of a higher neighbour
    else if (dw > kEdge || dn > kEdge)
      c = c.shaded(1.35);  // lit rim of a higher cell
    else if (de > kEdge || ds > kEdge)
      c = c.shaded(0.78);  // rim facing away from the light
    return c;
  });
  std::set<double> levels;
  const auto& e = map.elevationLayer();
  for (Eigen::Index i = 0; i < e.size() && levels.size() <= 8; ++i)
    if (ElevationMap::isGround(e(i)) && !(obstacles && e(i) > scale.obstacleAbove + 1e-6))
      levels.insert(std::round(e(i) * 1e4) / 1e4);
  m.setBar(scale, {levels.begin(), levels.end()});
  m.addSpecialEntries(map, obstacles, scale.obstacleAbove);
}

void MapPainter::drawScalarLayer(const ElevationMap& map, const Eigen::MatrixXf& layer,
                                 const ColourScale& scale) {
  Impl& m = *impl_;
  if (layer.rows() != map.cellsX() || layer.cols() != map.cellsY())
    throw std::invalid_argument("drawScalarLayer: the layer's size differs from the map's");
  const double span = std::max(scale.max - scale.min, 1e-9);
  m.raster(map, [&](int ix, int iy) {
    const float z = map.at({ix, iy});
    if (auto s = Impl::special(z, ix, iy)) return *s;
    const float v = layer(ix, iy);
    if (!std::isfinite(v)) return palette::kUnknown;
    return viridis(scale.colourLow + (1.0 - scale.colourLow) * (v - scale.min) / span);
  });
  m.setBar(scale, {});
  m.addSpecialEntries(map, false, 0.0);
}

void MapPainter::drawGoal(const GoalRegion& goal) {
  drawCircle(goal.center, goal.radius, palette::kGoal, palette::kGoal.withAlpha(0.30), 2.5);
  const double r = 6.0;
  const Eigen::Vector2d c = toPixel(goal.center);
  cairo_t* cr = impl_->cr;
  setColour(cr, palette::kGoal);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, c.x() - r, c.y());
  cairo_line_to(cr, c.x() + r, c.y());
  cairo_move_to(cr, c.x(), c.y() - r);
  cairo_line_to(cr, c.x(), c.y() + r);
  cairo_stroke(cr);
  addLegendEntry({Swatch::Circle, palette::kGoal, fmt::format("goal (r = {:.2f} m)", goal.radius)});
}

void MapPainter::drawFootstep(const Footstep& f, const FootGeometry& g, const std::string& label,
                              const FootStyle& style) {
  Impl& m = *impl_;
  cairo_t* cr = m.cr;
  const Rgba colour = f.foot == Foot::Left ? palette::kLeftFoot : palette::kRightFoot;
  const auto corners = footprintOf(f.xy(), f.theta, g).corners();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d p = toPixel(corners[i]);
    if (i == 0)
      cairo_move_to(cr, p.x(), p.y());
    else
      cairo_line_to(cr, p.x(), p.y());
  }
  cairo_close_path(cr);
  setColour(cr, colour.withAlpha(style.fillAlpha));
  cairo_fill_preserve(cr);
  setColour(cr, colour.shaded(0.45));
  cairo_set_line_width(cr, style.outlineWidth);
  cairo_stroke(cr);
  if (style.heading) {
    const Vec2 dir(std::cos(f.theta), std::sin(f.theta));
    const Eigen::Vector2d a = toPixel(f.xy()), b = toPixel(f.xy() + 0.4 * g.length * dir);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }
  if (!label.empty())
    drawText(f.xy(), label, palette::kInk, std::clamp(0.8 * g.width * m.ppm, 7.0, 14.0));
}

void MapPainter::drawFootsteps(const std::vector<Footstep>& steps, const FootGeometry& g,
                               bool numbered, const FootStyle& style) {
  for (std::size_t i = 0; i < steps.size(); ++i)
    drawFootstep(steps[i], g, numbered ? std::to_string(i + 1) : std::string{}, style);
  if (!steps.empty()) {
    addLegendEntry({Swatch::Foot, palette::kLeftFoot, "left foot"});
    addLegendEntry({Swatch::Foot, palette::kRightFoot, "right foot"});
  }
}

void MapPainter::drawStance(const Stance& s, const FootGeometry& g) {
  FootStyle style;
  style.fillAlpha = 0.85;
  style.outlineWidth = 1.5;
  drawFootstep(s.support, g, {}, style);
  drawFootstep(s.swing, g, {}, style);
  addLegendEntry({Swatch::Foot, palette::kLeftFoot, "left foot (start)"});
  addLegendEntry({Swatch::Foot, palette::kRightFoot, "right foot (start)"});
}

void MapPainter::drawPolyline(const std::vector<Vec2>& points, const Rgba& colour, double width,
                              double dash) {
  if (points.size() < 2) return;
  cairo_t* cr = impl_->cr;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d p = toPixel(points[i]);
    if (i == 0)
      cairo_move_to(cr, p.x(), p.y());
    else
      cairo_line_to(cr, p.x(), p.y());
  }
  setColour(cr, colour);
  cairo_set_line_width(cr, width);
  if (dash > 0) cairo_set_dash(cr, &dash, 1, 0.0);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

void MapPainter::drawSegment(const Vec2& a, const Vec2& b, const Rgba& colour, double width) {
  drawPolyline({a, b}, colour, width);
}

void MapPainter::drawCircle(const Vec2& center, double radius, const Rgba& stroke,
                            const std::optional<Rgba>& fill, double width) {
  cairo_t* cr = impl_->cr;
  const Eigen::Vector2d c = toPixel(center);
  cairo_new_path(cr);
  cairo_arc(cr, c.x(), c.y(), radius * impl_->ppm, 0.0, 2.0 * kPi);
  if (fill) {
    setColour(cr, *fill);
    cairo_fill_preserve(cr);
  }
  if (width > 0) {
    setColour(cr, stroke);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
}

void MapPainter::drawDot(const Vec2& center, double radiusPx, const Rgba& colour) {
  cairo_t* cr = impl_->cr;
  const Eigen::Vector2d c = toPixel(center);
  cairo_new_path(cr);
  cairo_arc(cr, c.x(), c.y(), radiusPx, 0.0, 2.0 * kPi);
  setColour(cr, colour);
  cairo_fill(cr);
}

void MapPainter::drawText(const Vec2& at, const std::string& text, const Rgba& colour,
                          double sizePx) {
  cairo_t* cr = impl_->cr;
  impl_->font(cr, sizePx > 0 ? sizePx : impl_->opt.fontSize);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  const Eigen::Vector2d p = toPixel(at);
  cairo_move_to(cr, p.x() - ext.x_bearing - 0.5 * ext.width,
                p.y() - ext.y_bearing - 0.5 * ext.height);
  setColour(cr, colour);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

void MapPainter::setTitle(const std::string& title) {
  impl_->title = title;
}
void MapPainter::setSubtitle(const std::string& subtitle) {
  impl_->subtitle = subtitle;
}
void MapPainter::addLegendEntry(const LegendEntry& entry) {
  impl_->addLegend(entry);
}
const std::vector<LegendEntry>& MapPainter::legend() const {
  return impl_->legend;
}

void MapPainter::Impl::decorate(cairo_t* c) const {
  const double fs = opt.fontSize;
  // Map frame.
  cairo_rectangle(c, mapX - 0.5, mapY - 0.5, mapW + 1.0, mapH + 1.0);
  setColour(c, palette::kInk);
  cairo_set_line_width(c, 1.0);
  cairo_stroke(c);
  // Title.
  if (opt.titleHeight > 0 && !title.empty()) {
    font(c, 1.4 * fs, true);
    cairo_move_to(c, mapX, opt.margin + 0.7 * opt.titleHeight);
    setColour(c, palette::kInk);
    cairo_show_text(c, title.c_str());
    if (!subtitle.empty()) {
      font(c, fs);
      cairo_set_source_rgba(c, 0.35, 0.35, 0.4, 1.0);
      cairo_show_text(c, ("   " + subtitle).c_str());
    }
  }
  // Scale bar: a nice length near a fifth of the map width, in alternating halves.
  {
    const double len = niceLength((view.max.x() - view.min.x()) / 5.0);
    const double x0 = mapX, y0 = mapY + mapH + 14.0, w = len * ppm, h = 7.0;
    for (int i = 0; i < 2; ++i) {
      cairo_rectangle(c, x0 + i * w / 2, y0, w / 2, h);
      if (i == 0)
        setColour(c, palette::kInk);
      else
        setColour(c, palette::kPaper);
      cairo_fill_preserve(c);
      setColour(c, palette::kInk);
      cairo_set_line_width(c, 1.0);
      cairo_stroke(c);
    }
    font(c, fs);
    const std::string label =
        len >= 1.0 ? fmt::format("{:g} m", len) : fmt::format("{:g} cm", len * 100);
    cairo_move_to(c, x0 + w + 8.0, y0 + h);
    cairo_show_text(c, label.c_str());
    const std::string scale = fmt::format("1 px = {:.1f} mm   x right, y up", 1000.0 / ppm);
    cairo_text_extents_t ext;
    cairo_text_extents(c, scale.c_str(), &ext);
    cairo_move_to(c, mapX + mapW - ext.width - ext.x_bearing, y0 + h);
    cairo_set_source_rgba(c, 0.35, 0.35, 0.4, 1.0);
    cairo_show_text(c, scale.c_str());
  }
  if (opt.legendWidth <= 0) return;
  // Legend panel: colour bar, then the entries.
  const double lx = mapX + mapW + 20.0;
  double ly = mapY;
  if (bar) {
    font(c, fs, true);
    setColour(c, palette::kInk);
    cairo_move_to(c, lx, ly + fs);
    cairo_show_text(c, bar->label.c_str());
    ly += fs + 10.0;
    const double bw = 22.0, bh = std::clamp(0.45 * mapH, 120.0, 260.0);
    const int n = 128;
    for (int i = 0; i < n; ++i) {
      const double t0 = static_cast<double>(i) / n;
      cairo_rectangle(c, lx, ly + bh * (1.0 - t0 - 1.0 / n), bw, bh / n + 0.5);
      setColour(c, viridis(bar->colourLow + (1.0 - bar->colourLow) * (t0 + 0.5 / n)));
      cairo_fill(c);
    }
    cairo_rectangle(c, lx, ly, bw, bh);
    setColour(c, palette::kInk);
    cairo_set_line_width(c, 1.0);
    cairo_stroke(c);
    font(c, fs);
    const double span = std::max(bar->max - bar->min, 1e-9);
    double step = 1.0;
    if (ticks.size() >= 2) {
      step = 1e9;
      for (std::size_t i = 1; i < ticks.size(); ++i) step = std::min(step, ticks[i] - ticks[i - 1]);
    } else {
      step = span;
    }
    double lastY = -1e9;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      const double v = ticks[i];
      const double y = ly + bh * (1.0 - (v - bar->min) / span);
      // Skip a label that would overlap the previous one (the top one always shows).
      if (std::abs(y - lastY) < 1.1 * fs && i + 1 != ticks.size()) continue;
      lastY = y;
      cairo_move_to(c, lx + bw, y);
      cairo_line_to(c, lx + bw + 5.0, y);
      cairo_stroke(c);
      cairo_move_to(c, lx + bw + 8.0, y + 0.35 * fs);
      cairo_show_text(c, tickLabel(v, step).c_str());
    }
    ly += bh + 24.0;
  }
  font(c, fs);
  const double sw = 16.0;
  for (const LegendEntry& e : legend) {
    const double cy = ly + sw / 2;
    switch (e.swatch) {
      case Swatch::Fill:
      case Swatch::Hatch:
        cairo_rectangle(c, lx, ly, sw, sw);
        setColour(c, e.colour);
        cairo_fill(c);
        if (e.swatch == Swatch::Hatch) {
          cairo_save(c);
          cairo_rectangle(c, lx, ly, sw, sw);
          cairo_clip(c);
          setColour(c, palette::kUnknownHatch);
          cairo_set_line_width(c, 3.0);
          for (double d = -sw; d < 2 * sw; d += 7.0) {
            cairo_move_to(c, lx + d, ly + sw);
            cairo_line_to(c, lx + d + sw, ly);
          }
          cairo_stroke(c);
          cairo_restore(c);
        }
        cairo_rectangle(c, lx, ly, sw, sw);
        setColour(c, palette::kInk);
        cairo_set_line_width(c, 1.0);
        cairo_stroke(c);
        break;
      case Swatch::Line:
        cairo_move_to(c, lx, cy);
        cairo_line_to(c, lx + sw, cy);
        setColour(c, e.colour);
        cairo_set_line_width(c, 2.5);
        cairo_stroke(c);
        break;
      case Swatch::Circle:
        cairo_new_path(c);
        cairo_arc(c, lx + sw / 2, cy, sw / 2 - 1, 0, 2 * kPi);
        setColour(c, e.colour.withAlpha(0.3));
        cairo_fill_preserve(c);
        setColour(c, e.colour);
        cairo_set_line_width(c, 2.0);
        cairo_stroke(c);
        break;
      case Swatch::Foot:
        cairo_rectangle(c, lx + 1, ly + 4, sw - 2, sw - 8);
        setColour(c, e.colour.withAlpha(0.85));
        cairo_fill_preserve(c);
        setColour(c, e.colour.shaded(0.45));
        cairo_set_line_width(c, 1.2);
        cairo_stroke(c);
        break;
    }
    setColour(c, palette::kInk);
    cairo_move_to(c, lx + sw + 8.0, cy + 0.35 * fs);
    cairo_show_text(c, e.label.c_str());
    ly += sw + 8.0;
  }
}

void MapPainter::render(cairo_t* cr) const {
  const Impl& m = *impl_;
  cairo_save(cr);
  cairo_new_path(cr);
  // The recording has the picture's extents, so painting it covers exactly the picture.
  cairo_rectangle(cr, 0, 0, m.width, m.height);
  setColour(cr, palette::kPaper);
  cairo_fill(cr);
  cairo_surface_flush(m.rec);
  cairo_set_source_surface(cr, m.rec, 0, 0);
  cairo_paint(cr);
  m.decorate(cr);
  cairo_restore(cr);
}

MapPainter paintScenario(const Scenario& s, const ElevationMap& map,
                         const ScenarioPictureOptions& options) {
  MapPainter p(map.bounds(), options.layout);
  if (options.clearance) {
    const Eigen::MatrixXf clearance = computeClearance(map, options.clearanceThreshold);
    float maxValue = 0.0f;
    for (Eigen::Index i = 0; i < clearance.size(); ++i)
      if (std::isfinite(clearance(i))) maxValue = std::max(maxValue, clearance(i));
    ColourScale scale;
    scale.min = 0.0;
    scale.max = maxValue > 0 ? maxValue : 1.0;
    scale.label = "clearance [m]";
    p.drawScalarLayer(map, clearance, scale);
  } else {
    p.drawElevation(map);
  }
  if (options.showGoal) p.drawGoal(s.goal);
  if (options.showStart) p.drawStance(initialStance(s, map), s.foot);
  p.setTitle(s.name.empty() ? std::string("scenario") : s.name);
  const Bounds b = map.bounds();
  // A world from a terrain map names its map file (and the patches drawn on top, if any).
  const std::string world =
      s.terrain
          ? fmt::format(
                "map {}{}", std::filesystem::path(s.terrain->file).filename().string(),
                s.patches.empty() ? std::string{} : fmt::format(" + {} patches", s.patches.size()))
          : fmt::format("{} patches", s.patches.size());
  p.setSubtitle(fmt::format(
      "{:.1f} m x {:.1f} m, {}, cells of {:.2f} m{}", b.max.x() - b.min.x(), b.max.y() - b.min.y(),
      world, map.resolution(),
      options.clearance ? fmt::format(", clearance threshold {:.2f} m", options.clearanceThreshold)
                        : std::string{}));
  return p;
}

}  // namespace wos::viz
