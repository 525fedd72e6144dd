#pragma once
/// @file gait_figure.hpp
/// The picture of an IS-MPC gait (issue 4, `wos gait --png`): three panels x(t), y(t), z(t) with
/// the CoM, the ZMP and the moving box as a band, step starts as markers and single-support
/// phases shaded; beside or below them a top view over the map (or a blank plane fitting the
/// footsteps) with the footsteps and the CoM and ZMP paths. The pieces (gaitChart, gaitTopView)
/// are public so that other pictures (walk logs) can reuse them.

#include <optional>
#include <string>
#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/gait/gait_params.hpp"
#include "wos/terrain/elevation_map.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/chart.hpp"
#include "wos/viz/figure.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::viz {

/// Colours of the gait pictures, shared by the chart and the top view.
namespace gait_palette {
/// Centre of mass.
inline constexpr Rgba kCom{0.08, 0.08, 0.10, 1.0};
/// Zero-moment point.
inline constexpr Rgba kZmp{0.84, 0.10, 0.22, 1.0};
/// Moving-box band fill.
inline constexpr Rgba kBox{0.10, 0.62, 0.56, 0.28};
/// Moving-box band edges.
inline constexpr Rgba kBoxEdge{0.05, 0.45, 0.40, 0.9};
/// Single-support shading.
inline constexpr Rgba kSingleSupport{0.35, 0.35, 0.55, 0.07};
}  // namespace gait_palette

/// A recorded gait: what the pictures are drawn from.
struct GaitRecord {
  std::vector<gait::GaitSample> samples;  ///< the generator's output, one per control step
  FootstepPlan plan;                      ///< the plan walked
  gait::GaitParams params;                ///< the parameters (box size d~, footprint)
  double firstStepTime = 0.0;             ///< GaitGenerator::firstStepTime(): start of step 1 [s]
};

/// Runs a GaitGenerator over `plan` from rest to finished() and records every sample. Throws
/// std::invalid_argument like the generator on an invalid plan or parameters.
GaitRecord recordGait(const FootstepPlan& plan, const gait::GaitParams& params = {});

/// Half extents [m] along world x and y of a box of size (sx, sy) turned by `yaw` [rad] about z:
/// (|cos| sx/2 + |sin| sy/2, |sin| sx/2 + |cos| sy/2).
Vec2 axisAlignedHalfExtent(double yaw, double sx, double sy);

/// The chart layout of the gait picture: 1000 px wide, panels 180 px high.
ChartOptions defaultGaitChartOptions();

/// Options of the gait pictures.
struct GaitFigureOptions {
  std::string title = "IS-MPC gait";  ///< the figure's title
  std::string subtitle;               ///< after the title (e.g. the plan file and its numbers)
  ChartOptions chart = defaultGaitChartOptions();  ///< layout of the three panels
  PainterOptions map;  ///< layout of the top view (its scale is set to fit)
  /// Top view beside the panels (true) or below them (false); nullopt: beside unless the view
  /// is so wide that it reads better below.
  std::optional<bool> mapBeside;
  double blankMargin = 0.25;       ///< border around the footsteps of a blank top view [m]
  bool numberFootsteps = true;     ///< label the footsteps 1..n in the top view
  bool shadeSingleSupport = true;  ///< shade single-support phases in the panels
};

/// The three panels x(t), y(t), z(t) [m] over t [s]: CoM, ZMP, the moving box as a band (in x
/// and y its axis-aligned extent in world axes, in z centre z -+ d~_z/2 as in Eq. 19), step
/// starts as markers labelled with the step number, single support shaded, and a caption saying
/// so.
TimeSeriesChart gaitChart(const GaitRecord& gait, const GaitFigureOptions& options = {});

/// The top view: the scenario's map picture (paintScenario) if both `scenario` and `map` are
/// given, else a blank plane with a metric grid fitting the footsteps and paths; then the
/// footsteps, the CoM path and the ZMP path. `pixelsPerMetre` <= 0 keeps options.map's scale.
MapPainter gaitTopView(const GaitRecord& gait, const GaitFigureOptions& options = {},
                       const Scenario* scenario = nullptr, const ElevationMap* map = nullptr,
                       double pixelsPerMetre = 0.0);

/// The whole gait picture: gaitChart and gaitTopView side by side (or stacked), the top view
/// scaled to the chart's height (or width), under the title. Save it with Figure::save.
Figure paintGait(const GaitRecord& gait, const GaitFigureOptions& options = {},
                 const Scenario* scenario = nullptr, const ElevationMap* map = nullptr);

}  // namespace wos::viz
