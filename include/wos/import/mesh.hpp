#pragma once
/// @file mesh.hpp
/// Triangle meshes (STL, ascii or binary; OBJ; read with assimp) ray-cast from above into an
/// elevation map: each cell takes the highest surface found by vertical rays at `samples` x
/// `samples` points spread evenly over the cell (1: the cell centre), the maximum over the rays
/// that hit; a cell no ray hits is unknown (or a hole).

#include <array>
#include <string>
#include <vector>

#include "wos/import/raster.hpp"

namespace wos::importer {

/// Which mesh axis points up.
enum class UpAxis {
  Z,  ///< z up (STL, most CAD and robotics exports)
  Y,  ///< y up (many OBJ exports): mesh (x, y, z) -> world (x, -z, y)
};

/// How a mesh is ray-cast.
struct MeshOptions {
  MapGeometry geometry;  ///< resolution (default 0.02 m) and bounds (default: the mesh's x-y box)
  int samples = 1;       ///< rays per cell along each axis, 1..8 (1: the centre)
  bool missIsHole = false;  ///< cells no ray hits: a hole instead of unknown
  UpAxis up = UpAxis::Z;    ///< the mesh's up axis
  double scale = 1.0;       ///< mesh units to metres [m per unit], e.g. 0.001 for millimetres
};

/// A triangle in world coordinates [m].
using Triangle3 = std::array<Vec3, 3>;

/// Ray-casts triangles from above (see the file comment); `source` names the input in errors
/// (bad options, no triangle, bounds).
ElevationMap rayCastFromAbove(const std::vector<Triangle3>& triangles, const MeshOptions& options,
                              const std::string& source);

/// Reads the triangles of a mesh file with assimp (node transforms applied, polygons
/// triangulated, then scaled and turned z-up as `options` say); an unreadable file is an
/// InputError naming it with assimp's message.
std::vector<Triangle3> readMeshTriangles(const std::string& path, const MeshOptions& options);

/// readMeshTriangles, then rayCastFromAbove.
ElevationMap importMesh(const std::string& path, const MeshOptions& options = {});

}  // namespace wos::importer
