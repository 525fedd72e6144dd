#pragma once
/// @file chart.hpp
/// Time-series charts with cairo: one or several stacked panels sharing the time axis, each with
/// its own value axis (nice 1-2-5 ticks, labels with units, grid lines), any number of line
/// series (colour, width, dash), shaded bands (a lower and an upper bound filled between them),
/// horizontal reference levels, and, across all panels, vertical markers (e.g. step starts) and
/// shaded time spans (e.g. single-support phases). A legend column, a title and a caption.
/// The chart keeps its data and lays itself out when rendered, so axis ranges follow the data.
///
/// Typical use (a walk log: CoM reference against the measured CoM):
/// @code
///   wos::viz::TimeSeriesChart chart;
///   chart.setTitle("walk");
///   wos::viz::Panel& x = chart.addPanel("CoM x [m]");
///   x.addSeries("reference", t, refX, wos::viz::LineStyle::dashed(wos::viz::palette::kInk));
///   x.addSeries("measured", t, measX);
///   for (double ts : stepStarts) chart.addMarker(ts);
///   chart.save("walk.png");  // or put it in a Figure beside a MapPainter
/// @endcode

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wos/viz/colormap.hpp"
#include "wos/viz/drawable.hpp"

namespace wos::viz {

/// Axis ticks: evenly spaced round values inside a range.
struct Ticks {
  double step = 1.0;           ///< spacing, 1, 2 or 5 times a power of ten (value units)
  std::vector<double> values;  ///< the tick values inside [lo, hi], ascending
};

/// Ticks for the range [lo, hi]: the smallest step of the form {1, 2, 5} x 10^k that gives at
/// most `maxCount` intervals over the range, and every multiple of it inside the range (values
/// within 1e-9 steps of a bound count as inside; values within 1e-9 steps of zero are exactly 0).
/// Throws std::invalid_argument unless lo and hi are finite, lo < hi and maxCount >= 1.
Ticks niceTicks(double lo, double hi, int maxCount);

/// A tick label: `value` with as many decimals as `step` needs (step 0.05: "0.15", step 2:
/// "14"); never "-0".
std::string formatTick(double value, double step);

/// The i-th colour of a categorical palette of 8 (Tableau-like, readable on white), cycling.
Rgba categorical(std::size_t i);

/// How a line is stroked.
struct LineStyle {
  std::optional<Rgba> colour;  ///< nullopt: the panel's next categorical colour
  double width = 1.6;          ///< line width [px]
  std::vector<double> dash;    ///< on/off lengths [px]; empty: solid

  /// A solid line.
  static LineStyle solid(const Rgba& colour, double width = 1.6);
  /// A dashed line, `on` px drawn and `off` px skipped.
  static LineStyle dashed(const Rgba& colour, double width = 1.6, double on = 6.0,
                          double off = 4.0);
};

/// A line series v(t): points joined in order; a NaN value or time breaks the line.
struct Series {
  std::string label;      ///< legend text (empty: not in the legend)
  std::vector<double> t;  ///< times [s] (or the chart's x unit)
  std::vector<double> v;  ///< values, same length as t (the panel's unit)
  LineStyle style;        ///< stroke (the colour is resolved when the series is added)
};

/// A shaded band between lower(t) and upper(t), e.g. the moving box's bounds; NaN breaks it.
struct Band {
  std::string label;          ///< legend text (empty: not in the legend)
  std::vector<double> t;      ///< times [s]
  std::vector<double> lower;  ///< lower bound, same length as t
  std::vector<double> upper;  ///< upper bound, same length as t
  Rgba fill;                  ///< fill colour (use a translucent one)
  std::optional<Rgba> edge;   ///< colour of thin lines along both bounds (nullopt: none)
  double edgeWidth = 0.8;     ///< width of those lines [px]
};

/// A horizontal reference line at a fixed value (a limit, a target).
struct Level {
  double value = 0.0;  ///< where (the panel's unit)
  std::string label;   ///< legend text (empty: not in the legend)
  LineStyle style;     ///< stroke (colour resolved when added)
};

/// A vertical line across all panels at one instant, e.g. the start of a step.
struct Marker {
  double t = 0.0;                      ///< instant [s]
  std::string label;                   ///< small text above the top panel (empty: none)
  Rgba colour{0.45, 0.45, 0.50, 0.8};  ///< line and label colour
  bool dashed = true;                  ///< dashed or solid line
};

/// A shaded interval of time across all panels, e.g. a single-support phase.
struct TimeSpan {
  double t0 = 0.0;                    ///< start [s]
  double t1 = 0.0;                    ///< end [s]
  Rgba fill{0.30, 0.30, 0.40, 0.07};  ///< fill colour (translucent)
  std::string label;                  ///< legend text (only the first span with a label shows)
};

/// One panel of a chart: a value axis and what is drawn against it.
class Panel {
 public:
  /// A panel whose value axis is labelled `yLabel` (units in brackets, e.g. "x [m]").
  explicit Panel(std::string yLabel = {});

  /// Sets the value-axis label.
  Panel& setYLabel(std::string label);
  /// Sets a short title drawn inside the panel's top-left corner.
  Panel& setTitle(std::string title);
  /// Fixes the value range to [lo, hi] (lo < hi; throws std::invalid_argument otherwise).
  Panel& setYRange(double lo, double hi);
  /// Returns to an automatic value range: the data's extent padded by 5% of its span on each
  /// side, at least `minSpan` wide (value units), optionally stretched to include zero.
  Panel& setAutoRange(double minSpan = 0.0, bool includeZero = false);
  /// Relative height of the panel (the chart's panelHeight times this) (> 0).
  Panel& setHeightWeight(double weight);

  /// Adds a line series; t and v must have the same length (std::invalid_argument otherwise).
  Panel& addSeries(std::string label, std::vector<double> t, std::vector<double> v,
                   LineStyle style = {});
  /// Adds a band between lower and upper; all three vectors of one length.
  Panel& addBand(std::string label, std::vector<double> t, std::vector<double> lower,
                 std::vector<double> upper, const Rgba& fill,
                 const std::optional<Rgba>& edge = std::nullopt);
  /// Adds a horizontal reference line.
  Panel& addLevel(double value, std::string label = {}, LineStyle style = {});

  /// The value-axis label.
  const std::string& yLabel() const { return yLabel_; }
  /// The panel title.
  const std::string& title() const { return title_; }
  /// Relative height.
  double heightWeight() const { return weight_; }
  /// The series, in drawing order.
  const std::vector<Series>& series() const { return series_; }
  /// The bands, in drawing order (drawn below the series).
  const std::vector<Band>& bands() const { return bands_; }
  /// The reference levels.
  const std::vector<Level>& levels() const { return levels_; }
  /// The value range that will be drawn: the fixed one, or the automatic one from the data
  /// ([0, 1] if there is none).
  std::pair<double, double> yRange() const;
  /// The time extent of the panel's data (nullopt if it has none) [s].
  std::optional<std::pair<double, double>> timeExtent() const;

 private:
  Rgba nextColour();
  std::string yLabel_, title_;
  std::vector<Series> series_;
  std::vector<Band> bands_;
  std::vector<Level> levels_;
  std::optional<std::pair<double, double>> fixed_;
  double minSpan_ = 0.0;
  bool includeZero_ = false;
  double weight_ = 1.0;
  std::size_t colours_ = 0;
};

/// Layout and style of a chart, in pixels.
struct ChartOptions {
  int width = 960;                 ///< whole picture width [px]
  int panelHeight = 190;           ///< plot height of a panel of weight 1 [px]
  int panelGap = 16;               ///< vertical gap between panels [px]
  int margin = 14;                 ///< white border around everything [px]
  int axisWidth = 74;              ///< room left of the plots for the value label and ticks [px]
  int legendWidth = 190;           ///< legend column right of the plots [px] (0: no legend)
  double fontSize = 13.0;          ///< base font size [px]
  double timeTickSpacing = 90.0;   ///< wanted distance between time ticks [px]
  double valueTickSpacing = 30.0;  ///< wanted distance between value ticks [px]
  std::string timeLabel = "time [s]";  ///< label of the shared time axis
  /// Series with more points than this many per plot pixel column are reduced to the first,
  /// lowest, highest and last point of every column before stroking (same look, small SVGs).
  double decimateAbove = 4.0;
};

/// A pixel rectangle: left, top, width, height [px].
struct PixelRect {
  double x = 0.0;  ///< left [px]
  double y = 0.0;  ///< top [px]
  double w = 0.0;  ///< width [px]
  double h = 0.0;  ///< height [px]
};

/// A stack of panels sharing the time axis, with a legend, title and caption.
class TimeSeriesChart : public Drawable {
 public:
  /// An empty chart with the given layout.
  explicit TimeSeriesChart(ChartOptions options = {});

  /// Appends a panel below the others and returns it for filling (valid until the next
  /// addPanel).
  Panel& addPanel(std::string yLabel = {}, double heightWeight = 1.0);
  /// Panel i (0: top); throws std::out_of_range.
  Panel& panel(std::size_t i);
  /// Panel i (0: top); throws std::out_of_range.
  const Panel& panel(std::size_t i) const;
  /// Number of panels.
  std::size_t panelCount() const { return panels_.size(); }

  /// Adds a vertical marker across all panels.
  void addMarker(const Marker& marker);
  /// Adds a vertical marker at t [s] with an optional label.
  void addMarker(double t, std::string label = {});
  /// The legend line describing the markers (e.g. "step start"); empty: no legend entry.
  void setMarkerLegend(std::string label);
  /// Adds a shaded time span across all panels.
  void addSpan(const TimeSpan& span);
  /// Fixes the time range [t0, t1] [s] (t0 < t1); otherwise it is the extent of the data.
  void setTimeRange(double t0, double t1);
  /// The time range that will be drawn [s].
  std::pair<double, double> timeRange() const;

  /// Sets the title (bold, top left).
  void setTitle(std::string title);
  /// Sets the subtitle (after the title, lighter).
  void setSubtitle(std::string subtitle);
  /// Sets the caption below the time axis; wrapped to the chart width, '\n' starts a new line.
  void setCaption(std::string caption);
  /// The options.
  const ChartOptions& options() const { return opt_; }

  /// Picture width [px].
  int width() const override;
  /// Picture height [px] (grows with the panels and the caption's lines).
  int height() const override;
  /// Paints the chart (see Drawable::render).
  void render(cairo_t* cr) const override;

  /// The plot rectangle of panel i in picture pixels.
  PixelRect plotArea(std::size_t i) const;
  /// Pixel position (x right, y down, picture's top-left origin) of (t, v) in panel i.
  Eigen::Vector2d toPixel(std::size_t i, double t, double v) const;

 private:
  int captionLines() const;
  double topOfPlots() const;
  ChartOptions opt_;
  std::vector<Panel> panels_;
  std::vector<Marker> markers_;
  std::vector<TimeSpan> spans_;
  std::string markerLegend_;
  std::optional<std::pair<double, double>> timeRange_;
  std::string title_, subtitle_, caption_;
};

}  // namespace wos::viz
