#include "wos/viz/chart.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cairo_util.hpp"

namespace wos::viz {
namespace {

using detail::Align;
using detail::setColour;
using detail::setFont;
using detail::showText;

constexpr double kPi = 3.14159265358979323846;
constexpr Rgba kGrid{0.90, 0.90, 0.92, 1.0};
constexpr Rgba kZeroLine{0.62, 0.62, 0.66, 1.0};
constexpr Rgba kFrame{0.42, 0.42, 0.46, 1.0};

bool finite(double v) {
  return std::isfinite(v);
}

// Extends [lo, hi] by the finite values of v.
void extend(const std::vector<double>& v, double& lo, double& hi) {
  for (double x : v)
    if (finite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
}

// The y-axis band above the plots holding marker labels [px].
double markerBand(const std::vector<Marker>& markers, double fs) {
  for (const Marker& m : markers)
    if (!m.label.empty()) return fs + 6.0;
  return 4.0;
}

// Breaks text into lines no wider than `width` [px] at spaces; '\n' forces a break.
std::vector<std::string> wrap(cairo_t* cr, const std::string& text, double width) {
  std::vector<std::string> lines;
  std::istringstream paragraphs(text);
  std::string paragraph;
  while (std::getline(paragraphs, paragraph)) {
    std::istringstream words(paragraph);
    std::string word, line;
    while (words >> word) {
      const std::string candidate = line.empty() ? word : line + " " + word;
      if (!line.empty() && detail::textWidth(cr, candidate) > width) {
        lines.push_back(line);
        line = word;
      } else {
        line = candidate;
      }
    }
    lines.push_back(line);
  }
  return lines;
}

// A scratch cairo context for measuring text outside render().
class Scratch {
 public:
  Scratch()
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1)),
        cr_(cairo_create(surface_)) {}
  ~Scratch() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  cairo_t* get() const { return cr_; }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

void applyStyle(cairo_t* cr, const LineStyle& s) {
  setColour(cr, s.colour.value_or(palette::kInk));
  cairo_set_line_width(cr, s.width);
  if (s.dash.empty())
    cairo_set_dash(cr, nullptr, 0, 0.0);
  else
    cairo_set_dash(cr, s.dash.data(), static_cast<int>(s.dash.size()), 0.0);
}

// Keeps pixel coordinates of far-off points within what cairo's fixed point handles.
double clampPx(double v) {
  return std::clamp(v, -1.0e5, 1.0e5);
}

// A legend entry of the chart.
struct LegendItem {
  enum class Kind { Line, Band, Span } kind = Kind::Line;
  LineStyle line;  // Line: the stroke
  Rgba fill;       // Band, Span: the fill
  std::optional<Rgba> edge;
  std::string label;
  bool same(const LegendItem& o) const {
    return kind == o.kind && label == o.label &&
           (kind == Kind::Line ? line.colour == o.line.colour && line.dash == o.line.dash
                               : fill == o.fill);
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ticks and colours.

Ticks niceTicks(double lo, double hi, int maxCount) {
  if (!finite(lo) || !finite(hi) || !(lo < hi) || maxCount < 1)
    throw std::invalid_argument(fmt::format(
        "niceTicks: need finite lo < hi and maxCount >= 1 (got [{}, {}], {})", lo, hi, maxCount));
  const double raw = (hi - lo) / maxCount;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * (1.0 - 1e-12)) {
      step = m * p;
      break;
    }
  Ticks t;
  t.step = step;
  const double eps = 1e-9;
  // Multiples k step with k in [first, last], k kept as a double (exact below 2^53, and the
  // count is bounded by maxCount + 1 whatever the magnitude of lo and hi).
  const double first = std::ceil(lo / step - eps), last = std::floor(hi / step + eps);
  const auto count = static_cast<int>(std::min(last - first, static_cast<double>(maxCount) + 1.0));
  for (int i = 0; i <= count; ++i) {
    double v = (first + i) * step;
    if (std::abs(v) < eps * step) v = 0.0;
    t.values.push_back(v);
  }
  return t;
}

std::string formatTick(double value, double step) {
  const int decimals =
      step >= 1.0 ? 0 : std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 12);
  std::string s = fmt::format("{:.{}f}", value, decimals);
  // "-0", "-0.00": a value that rounds to zero prints without its sign.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

Rgba categorical(std::size_t i) {
  static constexpr std::array<Rgba, 8> kColours{{
      {0.122, 0.467, 0.706, 1.0},  // blue
      {1.000, 0.498, 0.055, 1.0},  // orange
      {0.173, 0.627, 0.173, 1.0},  // green
      {0.839, 0.153, 0.157, 1.0},  // red
      {0.580, 0.404, 0.741, 1.0},  // purple
      {0.549, 0.337, 0.294, 1.0},  // brown
      {0.890, 0.467, 0.761, 1.0},  // pink
      {0.090, 0.745, 0.812, 1.0},  // cyan
  }};
  return kColours[i % kColours.size()];
}

LineStyle LineStyle::solid(const Rgba& colour, double width) {
  LineStyle s;
  s.colour = colour;
  s.width = width;
  return s;
}

LineStyle LineStyle::dashed(const Rgba& colour, double width, double on, double off) {
  LineStyle s = solid(colour, width);
  s.dash = {on, off};
  return s;
}

// ---------------------------------------------------------------------------------------------
// Panel.

Panel::Panel(std::string yLabel) : yLabel_(std::move(yLabel)) {}

Panel& Panel::setYLabel(std::string label) {
  yLabel_ = std::move(label);
  return *this;
}

Panel& Panel::setTitle(std::string title) {
  title_ = std::move(title);
  return *this;
}

Panel& Panel::setYRange(double lo, double hi) {
  if (!finite(lo) || !finite(hi) || !(lo < hi))
    throw std::invalid_argument(
        fmt::format("Panel::setYRange: need lo < hi, got [{}, {}]", lo, hi));
  fixed_ = std::make_pair(lo, hi);
  return *this;
}

Panel& Panel::setAutoRange(double minSpan, bool includeZero) {
  fixed_.reset();
  minSpan_ = std::max(0.0, minSpan);
  includeZero_ = includeZero;
  return *this;
}

Panel& Panel::setHeightWeight(double weight) {
  if (!(weight > 0) || !finite(weight))
    throw std::invalid_argument("Panel::setHeightWeight: the weight must be positive");
  weight_ = weight;
  return *this;
}

Rgba Panel::nextColour() {
  return categorical(colours_++);
}

Panel& Panel::addSeries(std::string label, std::vector<double> t, std::vector<double> v,
                        LineStyle style) {
  if (t.size() != v.size())
    throw std::invalid_argument(
        fmt::format("Panel::addSeries '{}': {} times but {} values", label, t.size(), v.size()));
  if (!style.colour) style.colour = nextColour();
  series_.push_back({std::move(label), std::move(t), std::move(v), std::move(style)});
  return *this;
}

Panel& Panel::addBand(std::string label, std::vector<double> t, std::vector<double> lower,
                      std::vector<double> upper, const Rgba& fill,
                      const std::optional<Rgba>& edge) {
  if (t.size() != lower.size() || t.size() != upper.size())
    throw std::invalid_argument(
        fmt::format("Panel::addBand '{}': {} times, {} lower and {} upper values", label, t.size(),
                    lower.size(), upper.size()));
  Band b;
  b.label = std::move(label);
  b.t = std::move(t);
  b.lower = std::move(lower);
  b.upper = std::move(upper);
  b.fill = fill;
  b.edge = edge;
  bands_.push_back(std::move(b));
  return *this;
}

Panel& Panel::addLevel(double value, std::string label, LineStyle style) {
  if (!style.colour) style.colour = kZeroLine;
  levels_.push_back({value, std::move(label), std::move(style)});
  return *this;
}

std::pair<double, double> Panel::yRange() const {
  if (fixed_) return *fixed_;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : series_) extend(s.v, lo, hi);
  for (const Band& b : bands_) {
    extend(b.lower, lo, hi);
    extend(b.upper, lo, hi);
  }
  for (const Level& l : levels_) extend({l.value}, lo, hi);
  if (!(lo <= hi)) return {0.0, 1.0};
  if (includeZero_) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  double span = hi - lo;
  // A flat signal still gets a readable axis: at least minSpan, or 1e-3 of its magnitude.
  const double floorSpan = std::max({minSpan_, 1e-3 * std::max(std::abs(lo), std::abs(hi)), 1e-9});
  if (span < floorSpan) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * floorSpan;
    hi = mid + 0.5 * floorSpan;
    span = floorSpan;
  }
  const double pad = 0.05 * span;
  return {includeZero_ && lo == 0.0 ? 0.0 : lo - pad, includeZero_ && hi == 0.0 ? 0.0 : hi + pad};
}

std::optional<std::pair<double, double>> Panel::timeExtent() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : series_) extend(s.t, lo, hi);
  for (const Band& b : bands_) extend(b.t, lo, hi);
  if (!(lo <= hi)) return std::nullopt;
  return std::make_pair(lo, hi);
}

// ---------------------------------------------------------------------------------------------
// TimeSeriesChart: layout.

TimeSeriesChart::TimeSeriesChart(ChartOptions options) : opt_(std::move(options)) {
  if (opt_.width < 2 * opt_.margin + opt_.axisWidth + opt_.legendWidth + 40)
    throw std::invalid_argument(
        fmt::format("TimeSeriesChart: width {} px leaves no room for the plots", opt_.width));
  if (opt_.panelHeight < 20)
    throw std::invalid_argument("TimeSeriesChart: panelHeight must be at least 20 px");
}

Panel& TimeSeriesChart::addPanel(std::string yLabel, double heightWeight) {
  Panel p(std::move(yLabel));
  p.setHeightWeight(heightWeight);
  panels_.push_back(std::move(p));
  return panels_.back();
}

Panel& TimeSeriesChart::panel(std::size_t i) {
  return panels_.at(i);
}

const Panel& TimeSeriesChart::panel(std::size_t i) const {
  return panels_.at(i);
}

void TimeSeriesChart::addMarker(const Marker& marker) {
  markers_.push_back(marker);
}

void TimeSeriesChart::addMarker(double t, std::string label) {
  Marker m;
  m.t = t;
  m.label = std::move(label);
  markers_.push_back(std::move(m));
}

void TimeSeriesChart::setMarkerLegend(std::string label) {
  markerLegend_ = std::move(label);
}

void TimeSeriesChart::addSpan(const TimeSpan& span) {
  spans_.push_back(span);
}

void TimeSeriesChart::setTimeRange(double t0, double t1) {
  if (!finite(t0) || !finite(t1) || !(t0 < t1))
    throw std::invalid_argument(
        fmt::format("TimeSeriesChart::setTimeRange: need t0 < t1, got [{}, {}]", t0, t1));
  timeRange_ = std::make_pair(t0, t1);
}

std::pair<double, double> TimeSeriesChart::timeRange() const {
  if (timeRange_) return *timeRange_;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Panel& p : panels_)
    if (const auto e = p.timeExtent()) {
      lo = std::min(lo, e->first);
      hi = std::max(hi, e->second);
    }
  for (const Marker& m : markers_) extend({m.t}, lo, hi);
  for (const TimeSpan& s : spans_) extend({s.t0, s.t1}, lo, hi);
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo < 1e-9) return {lo - 0.5, hi + 0.5};
  return {lo, hi};
}

void TimeSeriesChart::setTitle(std::string title) {
  title_ = std::move(title);
}

void TimeSeriesChart::setSubtitle(std::string subtitle) {
  subtitle_ = std::move(subtitle);
}

void TimeSeriesChart::setCaption(std::string caption) {
  caption_ = std::move(caption);
}

int TimeSeriesChart::width() const {
  return opt_.width;
}

double TimeSeriesChart::topOfPlots() const {
  const double fs = opt_.fontSize;
  const double titleBand = title_.empty() && subtitle_.empty() ? 0.0 : std::round(1.4 * fs + 18.0);
  return opt_.margin + titleBand + std::round(markerBand(markers_, fs));
}

PixelRect TimeSeriesChart::plotArea(std::size_t i) const {
  if (i >= panels_.size()) throw std::out_of_range("TimeSeriesChart::plotArea: no such panel");
  PixelRect r;
  r.x = opt_.margin + opt_.axisWidth;
  r.w = opt_.width - r.x - opt_.margin - (opt_.legendWidth > 0 ? opt_.legendWidth + 14 : 0);
  r.y = topOfPlots();
  for (std::size_t k = 0; k < i; ++k)
    r.y += std::round(panels_[k].heightWeight() * opt_.panelHeight) + opt_.panelGap;
  r.h = std::round(panels_[i].heightWeight() * opt_.panelHeight);
  return r;
}

Eigen::Vector2d TimeSeriesChart::toPixel(std::size_t i, double t, double v) const {
  const PixelRect r = plotArea(i);
  const auto [t0, t1] = timeRange();
  const auto [lo, hi] = panels_[i].yRange();
  return {r.x + (t - t0) / (t1 - t0) * r.w, r.y + r.h - (v - lo) / (hi - lo) * r.h};
}

int TimeSeriesChart::captionLines() const {
  if (caption_.empty()) return 0;
  const Scratch s;
  setFont(s.get(), opt_.fontSize * 0.92);
  return static_cast<int>(wrap(s.get(), caption_, opt_.width - 2.0 * opt_.margin).size());
}

int TimeSeriesChart::height() const {
  const double fs = opt_.fontSize;
  double bottom = topOfPlots();
  if (!panels_.empty()) {
    const PixelRect r = plotArea(panels_.size() - 1);
    bottom = r.y + r.h;
  }
  const double axis = 2.0 * fs + 20.0;  // tick labels and the time label
  const int lines = captionLines();
  const double caption = lines > 0 ? lines * std::round(1.3 * 0.92 * fs) + 8.0 : 0.0;
  return static_cast<int>(std::ceil(bottom + axis + caption + opt_.margin));
}

// ---------------------------------------------------------------------------------------------
// TimeSeriesChart: drawing.

void TimeSeriesChart::render(cairo_t* cr) const {
  const double fs = opt_.fontSize;
  const int w = width(), h = height();
  const auto [t0, t1] = timeRange();
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_clip(cr);
  setColour(cr, palette::kPaper);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);

  if (!title_.empty() || !subtitle_.empty())
    detail::showTitle(cr, title_, subtitle_, opt_.margin, opt_.margin + 1.4 * fs + 4.0, 1.4 * fs,
                      fs);

  // Time ticks, shared by every panel.
  double plotW = 0.0, plotX = 0.0;
  if (!panels_.empty()) {
    const PixelRect r = plotArea(0);
    plotW = r.w;
    plotX = r.x;
  }
  const Ticks tTicks =
      niceTicks(t0, t1, std::max(1, static_cast<int>(plotW / opt_.timeTickSpacing)));
  const auto xOf = [&](double t) { return plotX + (t - t0) / (t1 - t0) * plotW; };

  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const Panel& p = panels_[i];
    const PixelRect r = plotArea(i);
    const auto [lo, hi] = p.yRange();
    const auto yOf = [&, lo = lo, hi = hi](double v) {
      return clampPx(r.y + r.h - (v - lo) / (hi - lo) * r.h);
    };
    const auto xPx = [&](double t) { return clampPx(xOf(t)); };
    const Ticks vTicks =
        niceTicks(lo, hi, std::max(1, static_cast<int>(r.h / opt_.valueTickSpacing)));

    cairo_save(cr);
    cairo_rectangle(cr, r.x, r.y, r.w, r.h);
    cairo_clip(cr);
    // Spans, then the grid, then the data.
    for (const TimeSpan& s : spans_) {
      const double a = xPx(s.t0), b = xPx(s.t1);
      cairo_rectangle(cr, a, r.y, b - a, r.h);
      setColour(cr, s.fill);
      cairo_fill(cr);
    }
    setColour(cr, kGrid);
    cairo_set_line_width(cr, 1.0);
    for (double t : tTicks.values) {
      const double x = std::round(xOf(t)) + 0.5;
      cairo_move_to(cr, x, r.y);
      cairo_line_to(cr, x, r.y + r.h);
    }
    for (double v : vTicks.values) {
      const double y = std::round(yOf(v)) + 0.5;
      cairo_move_to(cr, r.x, y);
      cairo_line_to(cr, r.x + r.w, y);
    }
    cairo_stroke(cr);
    if (lo < 0.0 && hi > 0.0) {
      const double y = std::round(yOf(0.0)) + 0.5;
      setColour(cr, kZeroLine);
      cairo_move_to(cr, r.x, y);
      cairo_line_to(cr, r.x + r.w, y);
      cairo_stroke(cr);
    }
    for (const Band& b : p.bands()) {
      // One closed polygon per run of finite samples: along the lower bound, back along the upper.
      const std::size_t n = b.t.size();
      std::size_t a = 0;
      while (a < n) {
        const auto ok = [&](std::size_t k) {
          return finite(b.t[k]) && finite(b.lower[k]) && finite(b.upper[k]);
        };
        while (a < n && !ok(a)) ++a;
        std::size_t e = a;
        while (e < n && ok(e)) ++e;
        if (e > a) {
          for (std::size_t k = a; k < e; ++k) cairo_line_to(cr, xPx(b.t[k]), yOf(b.lower[k]));
          for (std::size_t k = e; k-- > a;) cairo_line_to(cr, xPx(b.t[k]), yOf(b.upper[k]));
          cairo_close_path(cr);
          setColour(cr, b.fill);
          cairo_fill(cr);
          if (b.edge) {
            for (const auto* bound : {&b.lower, &b.upper}) {
              for (std::size_t k = a; k < e; ++k) cairo_line_to(cr, xPx(b.t[k]), yOf((*bound)[k]));
              cairo_new_sub_path(cr);
            }
            setColour(cr, *b.edge);
            cairo_set_line_width(cr, b.edgeWidth);
            cairo_set_dash(cr, nullptr, 0, 0.0);
            cairo_stroke(cr);
          }
        }
        a = e;
      }
    }
    for (const Level& l : p.levels()) {
      const double y = yOf(l.value);
      applyStyle(cr, l.style);
      cairo_move_to(cr, r.x, y);
      cairo_line_to(cr, r.x + r.w, y);
      cairo_stroke(cr);
    }
    for (const Marker& m : markers_) {
      const double x = std::round(xOf(m.t)) + 0.5;
      LineStyle s =
          m.dashed ? LineStyle::dashed(m.colour, 1.0, 4.0, 3.0) : LineStyle::solid(m.colour, 1.0);
      applyStyle(cr, s);
      cairo_move_to(cr, x, r.y);
      cairo_line_to(cr, x, r.y + r.h);
      cairo_stroke(cr);
    }
    for (const Series& s : p.series()) {
      applyStyle(cr, s.style);
      const std::size_t n = s.t.size();
      const bool decimate = static_cast<double>(n) > opt_.decimateAbove * r.w;
      bool penDown = false;
      const auto emit = [&](std::size_t k) {
        const double x = xPx(s.t[k]), y = yOf(s.v[k]);
        if (penDown) {
          cairo_line_to(cr, x, y);
        } else {
          cairo_move_to(cr, x, y);
          penDown = true;
        }
      };
      // Decimation state: the current pixel column and the first, lowest, highest and last
      // point seen in it.
      long column = std::numeric_limits<long>::min();
      std::array<std::size_t, 4> keep{};
      bool open = false;
      const auto flush = [&]() {
        if (!open) return;
        std::array<std::size_t, 4> idx = keep;
        std::sort(idx.begin(), idx.end());
        for (std::size_t j = 0; j < idx.size(); ++j)
          if (j == 0 || idx[j] != idx[j - 1]) emit(idx[j]);
        open = false;
      };
      for (std::size_t k = 0; k < n; ++k) {
        if (!finite(s.t[k]) || !finite(s.v[k])) {
          flush();
          penDown = false;
          continue;
        }
        if (!decimate) {
          emit(k);
          continue;
        }
        const long col = static_cast<long>(std::floor(xOf(s.t[k])));
        if (!open || col != column) {
          flush();
          column = col;
          keep = {k, k, k, k};
          open = true;
          continue;
        }
        if (s.v[k] < s.v[keep[1]]) keep[1] = k;
        if (s.v[k] > s.v[keep[2]]) keep[2] = k;
        keep[3] = k;
      }
      flush();
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);

    // Frame, ticks and labels.
    setColour(cr, kFrame);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, r.x + 0.5, r.y + 0.5, r.w - 1.0, r.h - 1.0);
    cairo_stroke(cr);
    for (double t : tTicks.values) {
      const double x = std::round(xOf(t)) + 0.5;
      cairo_move_to(cr, x, r.y + r.h);
      cairo_line_to(cr, x, r.y + r.h + 4.0);
    }
    for (double v : vTicks.values) {
      const double y = std::round(yOf(v)) + 0.5;
      cairo_move_to(cr, r.x - 4.0, y);
      cairo_line_to(cr, r.x, y);
    }
    cairo_stroke(cr);
    setFont(cr, 0.92 * fs);
    setColour(cr, palette::kInk);
    for (double v : vTicks.values)
      showText(cr, formatTick(v, vTicks.step), r.x - 7.0, std::round(yOf(v)) + 0.36 * fs,
               Align::Right);
    if (!p.yLabel().empty()) {
      setFont(cr, fs);
      cairo_save(cr);
      cairo_translate(cr, opt_.margin + fs, r.y + 0.5 * r.h);
      cairo_rotate(cr, -0.5 * kPi);
      showText(cr, p.yLabel(), 0.0, 0.0, Align::Centre);
      cairo_restore(cr);
    }
    if (!p.title().empty()) {
      setFont(cr, 0.95 * fs, true);
      const double tw = detail::textWidth(cr, p.title());
      cairo_rectangle(cr, r.x + 1.0, r.y + 1.0, tw + 12.0, fs + 8.0);
      setColour(cr, palette::kPaper.withAlpha(0.8));
      cairo_fill(cr);
      setColour(cr, palette::kInk);
      showText(cr, p.title(), r.x + 7.0, r.y + fs + 3.0);
    }
    if (i + 1 == panels_.size()) {
      setFont(cr, 0.92 * fs);
      for (double t : tTicks.values)
        showText(cr, formatTick(t, tTicks.step), std::round(xOf(t)), r.y + r.h + 6.0 + fs,
                 Align::Centre);
      setFont(cr, fs);
      showText(cr, opt_.timeLabel, r.x + 0.5 * r.w, r.y + r.h + 2.0 * fs + 12.0, Align::Centre);
    }
  }

  // Marker labels above the top panel, skipping any that would overlap its left neighbour.
  if (!panels_.empty()) {
    const PixelRect top = plotArea(0);
    setFont(cr, 0.8 * fs);
    std::vector<const Marker*> sorted;
    for (const Marker& m : markers_)
      if (!m.label.empty() && m.t >= t0 && m.t <= t1) sorted.push_back(&m);
    std::sort(sorted.begin(), sorted.end(),
              [](const Marker* a, const Marker* b) { return a->t < b->t; });
    double lastRight = -1e9;
    for (const Marker* m : sorted) {
      const double x = xOf(m->t), tw = detail::textWidth(cr, m->label);
      if (x - 0.5 * tw < lastRight + 3.0) continue;
      setColour(cr, m->colour.withAlpha(1.0));
      showText(cr, m->label, x, top.y - 4.0, Align::Centre);
      lastRight = x + 0.5 * tw;
    }
  }

  // Legend column: each panel's entries from the panel's top, each entry once in the chart.
  if (opt_.legendWidth > 0 && !panels_.empty()) {
    std::vector<LegendItem> shown;
    const double lx = plotArea(0).x + plotW + 14.0, sw = 24.0, rowH = std::round(1.45 * fs);
    double ly = 0.0;
    for (std::size_t i = 0; i < panels_.size(); ++i) {
      std::vector<LegendItem> items;
      const Panel& p = panels_[i];
      for (const Band& b : p.bands())
        if (!b.label.empty())
          items.push_back({LegendItem::Kind::Band, {}, b.fill, b.edge, b.label});
      for (const Series& s : p.series())
        if (!s.label.empty()) items.push_back({LegendItem::Kind::Line, s.style, {}, {}, s.label});
      for (const Level& l : p.levels())
        if (!l.label.empty()) items.push_back({LegendItem::Kind::Line, l.style, {}, {}, l.label});
      if (i == 0) {
        for (const TimeSpan& s : spans_)
          if (!s.label.empty()) {
            items.push_back({LegendItem::Kind::Span, {}, s.fill, {}, s.label});
            break;
          }
        if (!markerLegend_.empty() && !markers_.empty()) {
          const Marker& m = markers_.front();
          items.push_back({LegendItem::Kind::Line,
                           m.dashed ? LineStyle::dashed(m.colour, 1.2, 4.0, 3.0)
                                    : LineStyle::solid(m.colour, 1.2),
                           {},
                           {},
                           markerLegend_});
        }
      }
      ly = std::max(ly, plotArea(i).y + 2.0);
      for (const LegendItem& it : items) {
        if (std::any_of(shown.begin(), shown.end(),
                        [&](const LegendItem& o) { return o.same(it); }))
          continue;
        shown.push_back(it);
        const double cy = ly + 0.5 * rowH;
        switch (it.kind) {
          case LegendItem::Kind::Line:
            applyStyle(cr, it.line);
            cairo_set_line_width(cr, std::max(it.line.width, 2.0));
            cairo_move_to(cr, lx, cy);
            cairo_line_to(cr, lx + sw, cy);
            cairo_stroke(cr);
            cairo_set_dash(cr, nullptr, 0, 0.0);
            break;
          case LegendItem::Kind::Band:
          case LegendItem::Kind::Span:
            cairo_rectangle(cr, lx, cy - 0.32 * rowH, sw, 0.64 * rowH);
            setColour(cr, it.kind == LegendItem::Kind::Span
                              ? it.fill.withAlpha(std::max(0.25, it.fill.a))
                              : it.fill);
            cairo_fill(cr);
            if (it.edge) {
              setColour(cr, *it.edge);
              cairo_set_line_width(cr, 0.8);
              cairo_move_to(cr, lx, cy - 0.32 * rowH + 0.5);
              cairo_line_to(cr, lx + sw, cy - 0.32 * rowH + 0.5);
              cairo_move_to(cr, lx, cy + 0.32 * rowH - 0.5);
              cairo_line_to(cr, lx + sw, cy + 0.32 * rowH - 0.5);
              cairo_stroke(cr);
            }
            break;
        }
        setFont(cr, 0.92 * fs);
        setColour(cr, palette::kInk);
        showText(cr, it.label, lx + sw + 7.0, cy + 0.34 * fs);
        ly += rowH;
      }
    }
  }

  // Caption under the time axis.
  if (!caption_.empty()) {
    setFont(cr, 0.92 * fs);
    setColour(cr, detail::kMutedInk);
    const double lineH = std::round(1.3 * 0.92 * fs);
    double y = h - opt_.margin - (captionLines() - 1) * lineH - 0.3 * fs;
    for (const std::string& line : wrap(cr, caption_, w - 2.0 * opt_.margin)) {
      showText(cr, line, opt_.margin, y);
      y += lineH;
    }
  }
  cairo_restore(cr);
}

}  // namespace wos::viz
