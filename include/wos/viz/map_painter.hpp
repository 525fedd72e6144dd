#pragma once
/// @file map_painter.hpp
/// Top-view pictures of a world of stairs with cairo: the elevation map (or any scalar layer) on a
/// colour scale, footsteps, polylines, circles and text in world coordinates [m] (x right, y up),
/// and the decorations every picture shares (title, colour bar and legend, metric scale bar).
/// Saved as PNG or SVG according to the file extension.
///
/// Typical use (what `wos show` does, and what plan and gait pictures start from):
/// @code
///   wos::viz::MapPainter p(map.bounds());
///   p.drawElevation(map);
///   p.drawGoal(scenario.goal);
///   p.drawStance(initialStance(scenario, map), scenario.foot);
///   p.setTitle("rod");
///   p.save("rod.png");
/// @endcode

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wos/core/types.hpp"
#include "wos/terrain/elevation_map.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/colormap.hpp"
#include "wos/viz/drawable.hpp"

namespace wos::viz {

/// Layout and style of a picture.
struct PainterOptions {
  /// Scale [pixels per metre]; <= 0 picks one so the map's longer side is about `targetMapPixels`.
  double pixelsPerMetre = 0.0;
  /// Longer side of the map area [px] when pixelsPerMetre is automatic.
  double targetMapPixels = 900.0;
  /// White border around the map area [px].
  int margin = 16;
  /// Height of the title band above the map [px] (0: no title band).
  int titleHeight = 40;
  /// Height of the band below the map holding the scale bar [px].
  int footerHeight = 44;
  /// Width of the legend panel right of the map [px] (0: no legend).
  int legendWidth = 200;
  /// Base font size [px].
  double fontSize = 14.0;
};

/// How a cell value is turned into a colour by drawElevation / drawScalarLayer.
struct ColourScale {
  double min = 0.0;                  ///< value at the bottom of the colour bar [m]
  double max = 1.0;                  ///< value at the top of the colour bar [m]
  std::string label = "height [m]";  ///< colour bar caption
  /// Position in the colormap [0, 1] of `min` (0.2 keeps the lowest level clear of the hole
  /// colour).
  double colourLow = 0.2;
  /// Values above this are obstacles, drawn in palette::kObstacle (NaN: no obstacle class) [m].
  double obstacleAbove = std::numeric_limits<double>::quiet_NaN();
};

/// The colour scale for heights used by drawElevation when none is given: it spans the chain of
/// height levels reachable from the most extended level by steps of at most `maxStep` [m] (up or
/// down); anything higher is an obstacle (walls, crates), anything lower stays on the scale.
ColourScale autoHeightScale(const ElevationMap& map, double maxStep = 0.16);

/// Kinds of legend swatches.
enum class Swatch {
  Fill,    ///< a filled square
  Hatch,   ///< a hatched square (unknown cells)
  Line,    ///< a short line
  Circle,  ///< a circle outline
  Foot,    ///< a small footprint rectangle
};

/// One legend entry.
struct LegendEntry {
  Swatch swatch = Swatch::Fill;  ///< how it is drawn
  Rgba colour;                   ///< its colour
  std::string label;             ///< its text
};

/// Style of a footstep rectangle.
struct FootStyle {
  double fillAlpha = 0.75;    ///< opacity of the fill
  double outlineWidth = 1.2;  ///< outline width [px]
  bool heading = true;        ///< draw a tick from the centre to the toe
};

/// Paints a top view of a map region; the picture is kept as vector drawing until saved or
/// rendered (it is a Drawable, so it can also be placed in a Figure beside a chart).
class MapPainter : public Drawable {
 public:
  /// A painter showing `view` (world rectangle [m]) with the given layout.
  explicit MapPainter(const Bounds& view, const PainterOptions& options = {});
  /// Frees the cairo resources.
  ~MapPainter() override;
  /// Not copyable (owns cairo objects).
  MapPainter(const MapPainter&) = delete;
  /// Not copyable.
  MapPainter& operator=(const MapPainter&) = delete;
  /// Movable.
  MapPainter(MapPainter&&) noexcept;
  /// Movable.
  MapPainter& operator=(MapPainter&&) noexcept;

  /// Picture width [px].
  int width() const override;
  /// Picture height [px].
  int height() const override;
  /// The scale in use [pixels per metre].
  double pixelsPerMetre() const;
  /// Pixel coordinates (x right, y down, origin at the picture's top-left) of a world point [m].
  Eigen::Vector2d toPixel(const Vec2& p) const;

  /// Draws the elevation layer: heights on `scale` (default: autoHeightScale), holes, unknown
  /// cells and obstacles in their palette colours, and a hillshade at height discontinuities.
  /// Adds the colour bar and the matching legend entries.
  void drawElevation(const ElevationMap& map, const std::optional<ColourScale>& scale = {});
  /// Draws a scalar layer of `map` (e.g. the clearance [m]) on `scale`; cells where the elevation
  /// is a hole or unknown keep those colours. Adds the colour bar.
  void drawScalarLayer(const ElevationMap& map, const Eigen::MatrixXf& layer,
                       const ColourScale& scale);
  /// Draws the goal disc (translucent fill, solid outline) and its legend entry.
  void drawGoal(const GoalRegion& goal);
  /// Draws one footstep as its footprint rectangle coloured by foot, with an optional label.
  void drawFootstep(const Footstep& f, const FootGeometry& g, const std::string& label = {},
                    const FootStyle& style = {});
  /// Draws footsteps in order; with `numbered` each is labelled by its 1-based index.
  void drawFootsteps(const std::vector<Footstep>& steps, const FootGeometry& g,
                     bool numbered = false, const FootStyle& style = {});
  /// Draws a stance (both feet, the swing foot labelled "swg") and the feet's legend entries.
  void drawStance(const Stance& s, const FootGeometry& g);
  /// Draws a polyline through world points; `width` [px]; `dash` [px] (0: solid).
  void drawPolyline(const std::vector<Vec2>& points, const Rgba& colour, double width = 1.5,
                    double dash = 0.0);
  /// Draws a segment between two world points; `width` [px].
  void drawSegment(const Vec2& a, const Vec2& b, const Rgba& colour, double width = 1.0);
  /// Draws a circle of `radius` [m]; `fill` optional; outline `width` [px] (0: none).
  void drawCircle(const Vec2& center, double radius, const Rgba& stroke,
                  const std::optional<Rgba>& fill = {}, double width = 1.5);
  /// Draws a dot of fixed size `radiusPx` [px] at a world point.
  void drawDot(const Vec2& center, double radiusPx, const Rgba& colour);
  /// Draws text centred at a world point; `sizePx` [px] (0: the base font size).
  void drawText(const Vec2& at, const std::string& text, const Rgba& colour = palette::kInk,
                double sizePx = 0.0);

  /// Sets the title shown above the map.
  void setTitle(const std::string& title);
  /// Sets the subtitle shown after the title in a lighter colour.
  void setSubtitle(const std::string& subtitle);
  /// Adds a legend entry (once per label; later calls with the same label are ignored).
  void addLegendEntry(const LegendEntry& entry);
  /// The legend entries so far.
  const std::vector<LegendEntry>& legend() const;

  /// Paints the picture with its decorations (title, colour bar, legend, scale bar) into `cr`
  /// (see Drawable::render). save(path), inherited from Drawable, writes it as PNG or SVG.
  void render(cairo_t* cr) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Options of paintScenario.
struct ScenarioPictureOptions {
  PainterOptions layout;             ///< picture layout
  bool clearance = false;            ///< draw the clearance layer instead of the heights
  double clearanceThreshold = 0.16;  ///< max(dz-, dz+) for the clearance map [m]
  bool showStart = true;             ///< draw the start stance
  bool showGoal = true;              ///< draw the goal region
};

/// The base picture of a scenario: map (heights or clearance), goal, start stance, title. Plans
/// and gaits draw on top of it before saving.
MapPainter paintScenario(const Scenario& s, const ElevationMap& map,
                         const ScenarioPictureOptions& options = {});

}  // namespace wos::viz
