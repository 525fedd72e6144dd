#pragma once
/// @file scenario.hpp
/// A world of stairs scenario (paper Sec. 2): horizontal patches (prisms whose whole volume below
/// the top is solid), an optional ground, the initial stance and the goal region. The file format
/// (YAML) is documented in docs/scenario-format.md.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wos/core/types.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos {

/// A horizontal patch: a prism of rectangular section whose top is at `height` [m].
struct Patch {
  Vec2 center = Vec2::Zero();  ///< centre of the section [m]
  Vec2 size = Vec2::Zero();    ///< extent along its own x and y axes [m]
  double yaw = 0.0;            ///< orientation of the section [rad]
  double height = 0.0;         ///< z of the top face [m]
  std::string name;            ///< optional label ("wall", "step 3", ...)

  /// The section seen from above.
  OrientedRect section() const { return {center, yaw, size.x(), size.y()}; }
};

/// The goal region G: a disc of the plane (paper Sec. 3.2.4: radius 0.5 m).
struct GoalRegion {
  Vec2 center = Vec2::Zero();  ///< [m]
  double radius = 0.5;         ///< [m]
  /// True if the planar point lies in G.
  bool contains(const Vec2& p) const { return (p - center).norm() <= radius; }
};

/// A timed waypoint of a moving obstacle's centre.
struct Waypoint {
  double t = 0.0;              ///< time [s]
  Vec2 center = Vec2::Zero();  ///< patch centre at time t [m]
};

/// A patch that appears, moves and disappears while the robot walks (the paper's dynamic Maze,
/// Sec. 4.5): present for appearAt <= t < disappearAt; its centre follows the waypoints piecewise
/// linearly (before the first waypoint it rests at the first, after the last at the last).
struct MovingObstacle {
  Patch patch;            ///< the patch (its centre is the rest position if there are no waypoints)
  double appearAt = 0.0;  ///< [s]
  double disappearAt = std::numeric_limits<double>::infinity();  ///< [s]
  std::vector<Waypoint> path;                                    ///< strictly increasing times

  /// True if the obstacle exists at time t [s].
  bool activeAt(double t) const { return t >= appearAt && t < disappearAt; }
  /// The patch as it is at time t [s] (centre interpolated along the path).
  Patch at(double t) const;
};

/// A planar pose of a foot in the scenario file: x, y [m] and yaw [rad]; z comes from the map.
struct FootPose {
  Vec2 xy = Vec2::Zero();  ///< [m]
  double yaw = 0.0;        ///< [rad]
};

/// A world given as an elevation map file (scenario field `terrain.map`, docs/scenario-format.md):
/// its cells are the ground (NaN cells stay unknown, -inf cells are holes).
struct TerrainMap {
  std::string file;  ///< the map's JSON header, an absolute path (as written back by toYaml)
  std::shared_ptr<const ElevationMap> map;  ///< its elevation layer (other layers dropped)
};

/// Everything a scenario file holds.
struct Scenario {
  std::string name;                   ///< scenario name
  std::string description;            ///< free text
  std::string source;                 ///< file it was read from ("" if built in code)
  double resolution = 0.02;           ///< map cell size [m] (a terrain map's, if there is one)
  Bounds bounds;                      ///< map extent [m] (a terrain map's, if there is one)
  std::optional<TerrainMap> terrain;  ///< the world's ground as a map (patches drawn on top)
  std::vector<Patch> patches;         ///< the patches
  std::optional<double> ground;  ///< height of the ground outside the patches; none: a hole [m]
  /// Coulomb friction coefficient of the ground for the simulation; none: the simulator's
  /// default (0.7) [-].
  std::optional<double> friction;
  FootPose startLeft;             ///< initial left foot
  FootPose startRight;            ///< initial right foot
  Foot startSwing = Foot::Right;  ///< which foot moves first (f_swg^ini)
  GoalRegion goal;                ///< goal region G
  FootGeometry foot;              ///< the robot's sole (robot.foot_length / robot.foot_width)
  std::vector<MovingObstacle> movingObstacles;  ///< scripted dynamic obstacles (may be empty)

  /// True if the world changes over time.
  bool isDynamic() const { return !movingObstacles.empty(); }
  /// The static patches plus the moving obstacles present at time t [s].
  std::vector<Patch> patchesAt(double t) const;
};

/// Allowed range of the map resolution [m].
inline constexpr double kMinResolution = 0.005, kMaxResolution = 0.2;

/// Reads and validates a scenario file; every problem is an InputError naming file, field, value.
Scenario loadScenario(const std::string& path);
/// Parses and validates scenario YAML text; `source` names it in errors.
Scenario parseScenario(const std::string& yamlText, const std::string& source);
/// Writes a scenario back as YAML in the documented format (loadScenario(toYaml(s)) == s).
std::string toYaml(const Scenario& s);

/// Rasterises the patches into an elevation map: each cell gets the highest top among the patches
/// overlapping it with positive area (conservative at patch borders) and the terrain map's height
/// there; without either, the terrain map's value (unknown or hole), else the ground, else kHole.
ElevationMap buildElevationMap(const Scenario& s);
/// The elevation map of the world as it is at time t [s] (moving obstacles included).
ElevationMap buildElevationMap(const Scenario& s, double t);

/// The initial stance with heights read from the map (f_swg^ini, f_sup^ini).
Stance initialStance(const Scenario& s, const ElevationMap& map);

/// Height of a footstep's footprint if every overlapped cell has one and the same ground height
/// (within `tolerance` [m]); nullopt if a cell is a hole, unknown, or at another height. This is
/// the geometric core of requirement R1 for a fully known map.
std::optional<double> footprintHeight(const ElevationMap& map, const OrientedRect& footprint,
                                      double tolerance = 1e-4);

/// The footprint rectangle of a foot pose.
inline OrientedRect footprintOf(const Vec2& xy, double yaw, const FootGeometry& g) {
  return {xy, yaw, g.length, g.width};
}

}  // namespace wos
