#pragma once
/// @file scene.hpp
/// The MuJoCo scene of a scenario, generated as MJCF text: the robot file's XML plus the world of
/// stairs (paper Sec. 2): each patch a solid box from its top down to below the lowest level, the
/// ground (if the scenario has one) a box over the map bounds, lights; where there is neither a
/// patch nor ground the world is a bottomless hole. Each moving obstacle is a mocap body with one
/// box geom. Every world geom is in geom group 0 (what the depth camera sees).

#include <string>

#include "wos/terrain/scenario.hpp"

namespace wos::sim {

/// Options of the generated scene.
struct SceneOptions {
  double depthBelowLowest = 0.5;  ///< how far boxes reach below the lowest top [m]
  double groundMargin = 1.0;      ///< the ground box extends this far beyond the map bounds [m]
  std::size_t maxTerrainBoxes = 10000;  ///< the most boxes a terrain map may become
  /// How far [cells] a terrain box reaches under its neighbours of at least its height
  /// (overlappedTerrainBox): 0 leaves the seams between boxes of one height bare.
  int terrainBoxOverlapCells = 2;
};

/// A box of the world built from a terrain map: the cells [ix0, ix1) x [iy0, iy1), all of ground
/// at one height.
struct TerrainBox {
  int ix0 = 0, iy0 = 0;  ///< first cell (inclusive)
  int ix1 = 0, iy1 = 0;  ///< last cell + 1 (exclusive)
  float height = 0.0f;   ///< the cells' height: the box's top [m]
};

/// The ground cells of `map` as disjoint rectangles of one height each, covering every cell of
/// ground exactly once and no hole or unknown cell: greedy maximal rectangles (from the lowest
/// unassigned cell, as far along y as the height stays, then as far along x as that whole run
/// does). Stops after `limit` boxes (the result then has limit + 1 entries: too many).
std::vector<TerrainBox> terrainBoxes(const ElevationMap& map, std::size_t limit);

/// Box `b` of `map` grown on each side by up to `cells` cells, as long as the whole strip it
/// covers there is ground at least as high as its top (so it stays hidden under the neighbours
/// and the world's surface is unchanged). Without it, a sole landing across the seam between two
/// boxes of one height meets the edge of one of them: MuJoCo's box-box collision reports a
/// contact with a horizontal normal there (a sideways force, and a riser contact in the walk's
/// quality; measured on an imported cloud's floor of 2-4 cm strips: riser forces of 27 and 198 N
/// in 2 of 10 walks, none with the overlap on the same ten plans).
TerrainBox overlappedTerrainBox(const ElevationMap& map, const TerrainBox& b, int cells);

/// The lowest z of the generated world's boxes [m] (below it there is nothing but holes): the
/// lowest top (patch, ground or terrain map cell) minus depthBelowLowest.
double sceneBottom(const Scenario& s, const SceneOptions& options = {});

/// The z [m] of an absent moving obstacle's centre: 100 m below sceneBottom, out of every ray's
/// and the robot's reach.
double hiddenObstacleZ(const Scenario& s, const SceneOptions& options = {});

/// The name of moving obstacle i's mocap body in the scene ("moving_obstacle_<i>").
std::string movingObstacleBodyName(std::size_t i);

/// The MJCF of the scene: `robotXml` (a complete <mujoco> document whose <worldbody> holds the
/// robot) with the scenario's geometry, materials and lights inserted. Throws std::runtime_error
/// if the robot XML has no <worldbody>, InputError naming the terrain map if it would take more
/// than options.maxTerrainBoxes boxes.
std::string sceneXml(const Scenario& s, const std::string& robotXml,
                     const SceneOptions& options = {});

}  // namespace wos::sim
