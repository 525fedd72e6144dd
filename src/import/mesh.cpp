#include "wos/import/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <limits>

#include "wos/core/error.hpp"

namespace wos::importer {

ElevationMap rayCastFromAbove(const std::vector<Triangle3>& tris, const MeshOptions& o,
                              const std::string& source) {
  if (o.samples < 1 || o.samples > 8)
    throw InputError(source, "samples", "rays per cell along each axis must lie in [1, 8]",
                     std::to_string(o.samples));
  if (tris.empty()) throw InputError(source, "triangles", "the mesh has no triangle");
  const double r = o.geometry.resolution.value_or(0.02);
  Bounds b;
  if (o.geometry.bounds) {
    b = *o.geometry.bounds;
  } else {
    b.min = b.max = tris.front()[0].head<2>();
    for (const Triangle3& t : tris)
      for (const Vec3& v : t) {
        b.min = b.min.cwiseMin(v.head<2>());
        b.max = b.max.cwiseMax(v.head<2>());
      }
    // Mesh files store float coordinates (-3.2 reads as -3.2000000477): a few float roundings
    // inside, so that a box drawn on the grid does not grow a ring of empty cells.
    const auto shrink = [](double v) { return 4 * 1.1920929e-7 * std::max(1.0, std::abs(v)); };
    for (int k = 0; k < 2; ++k) {
      b.min[k] += shrink(b.min[k]);
      b.max[k] -= shrink(b.max[k]);
    }
  }
  checkGeometry(b, r, source);
  ElevationMap map(b, r, ElevationMap::kUnknown);
  const int s = o.samples;
  const long sx = static_cast<long>(map.cellsX()) * s, sy = static_cast<long>(map.cellsY()) * s;
  if (static_cast<double>(sx) * static_cast<double>(sy) > ElevationMap::kMaxCells)
    throw InputError(source, "samples", "more than 40 million rays; lower --samples",
                     std::to_string(s));
  const double step = r / s;
  const Vec2 first = map.origin() + Vec2::Constant(0.5 * step);  // sample (0, 0)
  constexpr float kMiss = -std::numeric_limits<float>::infinity();
  std::vector<float> top(static_cast<std::size_t>(sx * sy), kMiss);
  for (const Triangle3& t : tris) {
    const Vec2 a = t[0].head<2>(), bb = t[1].head<2>(), c = t[2].head<2>();
    const double area = (bb - a).x() * (c - a).y() - (bb - a).y() * (c - a).x();
    const double scale = (bb - a).squaredNorm() + (c - a).squaredNorm() + 1e-300;
    if (!std::isfinite(area) || std::abs(area) <= 1e-12 * scale) continue;  // vertical or bad
    const Vec2 lo = a.cwiseMin(bb).cwiseMin(c), hi = a.cwiseMax(bb).cwiseMax(c);
    const long i0 = std::max(0L, static_cast<long>(std::ceil((lo.x() - first.x()) / step - 1e-9)));
    const long i1 =
        std::min(sx - 1, static_cast<long>(std::floor((hi.x() - first.x()) / step + 1e-9)));
    const long j0 = std::max(0L, static_cast<long>(std::ceil((lo.y() - first.y()) / step - 1e-9)));
    const long j1 =
        std::min(sy - 1, static_cast<long>(std::floor((hi.y() - first.y()) / step + 1e-9)));
    // Barycentric weights by edge functions; points on an edge count (tolerance relative to the
    // triangle's size), so that rays on a seam between two triangles hit.
    const double tol = 1e-9 * std::abs(area);
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) {
        const Vec2 p = first + step * Vec2(static_cast<double>(i), static_cast<double>(j));
        const auto edge = [&](const Vec2& u, const Vec2& v) {
          return ((v - u).x() * (p - u).y() - (v - u).y() * (p - u).x()) / area;
        };
        const double w0 = edge(bb, c), w1 = edge(c, a), w2 = edge(a, bb);
        if (w0 < -tol || w1 < -tol || w2 < -tol) continue;
        const double z = w0 * t[0].z() + w1 * t[1].z() + w2 * t[2].z();
        float& cell = top[static_cast<std::size_t>(i * sy + j)];
        cell = std::max(cell, static_cast<float>(z));
      }
  }
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      float best = kMiss;
      for (int a = 0; a < s; ++a)
        for (int c = 0; c < s; ++c)
          best = std::max(best, top[static_cast<std::size_t>((static_cast<long>(ix) * s + a) * sy +
                                                             static_cast<long>(iy) * s + c)]);
      if (best != kMiss)
        map.set({ix, iy}, best);
      else if (o.missIsHole)
        map.set({ix, iy}, ElevationMap::kHole);
    }
  return map;
}

std::vector<Triangle3> readMeshTriangles(const std::string& path, const MeshOptions& o) {
  if (!(o.scale > 0 && std::isfinite(o.scale)))
    throw InputError(path, "scale", "must be a finite number > 0 [m per unit]",
                     fmt::format("{}", o.scale));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "no such file (or not a regular file)");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw InputError(path, "mesh", "cannot read the mesh", importer.GetErrorString());
  std::vector<Triangle3> tris;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      Triangle3 t;
      for (int k = 0; k < 3; ++k) {
        const unsigned idx = face.mIndices[k];
        if (idx >= mesh->mNumVertices)
          throw InputError(path, fmt::format("meshes[{}].faces[{}]", m, f),
                           "vertex index out of range", std::to_string(idx));
        const aiVector3D& v = mesh->mVertices[idx];
        const Vec3 p(v.x, v.y, v.z);
        t[k] = o.scale * (o.up == UpAxis::Z ? p : Vec3(p.x(), -p.z(), p.y()));
      }
      if (t[0].allFinite() && t[1].allFinite() && t[2].allFinite()) tris.push_back(t);
    }
  }
  return tris;
}

ElevationMap importMesh(const std::string& path, const MeshOptions& options) {
  return rayCastFromAbove(readMeshTriangles(path, options), options, path);
}

}  // namespace wos::importer
