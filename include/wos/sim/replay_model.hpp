#pragma once
/// @file replay_model.hpp
/// What a 3D replay needs of a simulated world (`wos view`, issue 17): every visible geom of the
/// compiled scene (the terrain's boxes as the simulator built them and the robot's own shapes,
/// meshes included) and the poses of the bodies they hang on for a given qpos. MuJoCo's types
/// stay inside sim: the rest of wos sees plain numbers.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "wos/core/types.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// The shape of a geom, as MuJoCo defines its size (MJCF `size`).
enum class GeomShape {
  Plane,      ///< size: half extents x, y [m]
  Sphere,     ///< size: radius [m]
  Capsule,    ///< size: radius, half length along z [m]
  Ellipsoid,  ///< size: the three radii [m]
  Cylinder,   ///< size: radius, half length along z [m]
  Box,        ///< size: half extents [m]
  Mesh,       ///< ReplayModel::meshes[mesh], in the geom's frame
};

/// One geom: its shape, the body it belongs to and its pose in that body's frame.
struct ReplayGeom {
  std::string name;                  ///< the geom's name, else its body's (may be empty)
  GeomShape shape = GeomShape::Box;  ///< the shape
  Vec3 size = Vec3::Zero();          ///< MuJoCo's size (see GeomShape) [m]
  int body = 0;                      ///< index into ReplayModel::bodies (0: the world)
  Vec3 position = Vec3::Zero();      ///< in the body's frame [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< in the body's frame
  Eigen::Vector4f rgba{0.5f, 0.5f, 0.5f, 1.0f};                     ///< colour and opacity [0, 1]
  int mesh = -1;       ///< index into ReplayModel::meshes (Mesh only)
  bool robot = false;  ///< part of the robot (a body below the free joint)
};

/// A triangle mesh in its geom's frame.
struct ReplayMesh {
  std::vector<float> vertices;  ///< x, y, z per vertex [m]
  std::vector<int> faces;       ///< three vertex indices per triangle
};

/// A point fixed to a body: the robot's control frames (the sole centres among them).
struct ReplaySite {
  std::string name;              ///< "left_sole", "right_sole", "pelvis", "torso", "head"
  int body = 0;                  ///< index into ReplayModel::bodies
  Vec3 position = Vec3::Zero();  ///< in the body's frame [m]
};

/// The visible geometry of a compiled scene.
struct ReplayModel {
  std::vector<std::string> bodies;  ///< body names (0: "world")
  std::vector<ReplayGeom> geoms;    ///< geoms of the visual groups 0-2 (the scene and the robot)
  std::vector<ReplayMesh> meshes;   ///< the meshes the geoms refer to
  std::vector<ReplaySite> sites;    ///< the robot's control frames (control::Frame order)
  int nq = 0;                       ///< size of the qpos the poses are computed from
};

/// The geometry of `sim`'s compiled world (its simulated model). Geoms of groups above 2
/// (MuJoCo's hidden ones) and fully transparent ones are left out.
ReplayModel replayModel(const Simulation& sim);

/// The poses of all bodies at time `t` [s] (where the moving obstacles then are) for the robot's
/// configuration `q` (nq): 7 numbers per body appended to `out`, position [m] then the
/// orientation quaternion w, x, y, z. Changes `sim`'s state: a replay's own Simulation, not a
/// running walk's.
void appendBodyPoses(Simulation& sim, double t, const Eigen::VectorXd& q, std::vector<float>& out);

}  // namespace wos::sim
