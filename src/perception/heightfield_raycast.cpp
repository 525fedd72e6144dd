#include "wos/perception/heightfield_raycast.hpp"

#include <cmath>
#include <limits>

namespace wos::perception {

double castRay(const ElevationMap& map, const Vec3& origin, const Vec3& dir, double maxRange) {
  // Amanatides-Woo traversal of the cells under the ray's ground projection; in each cell the ray
  // hits the column if its height at entry or exit is at or below the column top.
  const double r = map.resolution();
  const Vec2 o = origin.head<2>(), d = dir.head<2>();
  CellIndex c = map.index(o);
  const int stepX = d.x() > 0 ? 1 : -1, stepY = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double nextX = map.origin().x() + (c.ix + (stepX > 0 ? 1 : 0)) * r;
  const double nextY = map.origin().y() + (c.iy + (stepY > 0 ? 1 : 0)) * r;
  double tMaxX = std::abs(d.x()) > 1e-12 ? (nextX - o.x()) / d.x() : inf;
  double tMaxY = std::abs(d.y()) > 1e-12 ? (nextY - o.y()) / d.y() : inf;
  const double tDeltaX = std::abs(d.x()) > 1e-12 ? r / std::abs(d.x()) : inf;
  const double tDeltaY = std::abs(d.y()) > 1e-12 ? r / std::abs(d.y()) : inf;
  double tEnter = 0.0;
  while (tEnter <= maxRange) {
    const double tExit = std::min({tMaxX, tMaxY, maxRange});
    const float top = map.at(c);
    if (ElevationMap::isGround(top)) {
      const double zEnter = origin.z() + tEnter * dir.z();
      const double zExit = origin.z() + tExit * dir.z();
      if (zEnter <= top) return tEnter;                       // hits the column's side wall
      if (zExit <= top) return (top - origin.z()) / dir.z();  // hits the column's top face
    }
    if (tExit >= maxRange) break;
    tEnter = tExit;
    if (tMaxX < tMaxY) {
      c.ix += stepX;
      tMaxX += tDeltaX;
    } else {
      c.iy += stepY;
      tMaxY += tDeltaY;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void renderDepth(const ElevationMap& map, const CameraIntrinsics& K, const CameraPose& pose,
                 DepthImage& out, const StructuredLightNoise* noise, std::mt19937_64* rng) {
  out.width = K.width;
  out.height = K.height;
  out.depth.assign(static_cast<std::size_t>(K.width) * K.height,
                   std::numeric_limits<float>::quiet_NaN());
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray = K.ray(u, v);
      const Vec3 dir = (pose.rotation * ray).normalized();
      const double t = castRay(map, pose.translation, dir, K.maxRange * ray.norm());
      if (std::isnan(t)) continue;
      double depth = t / ray.norm();  // along the optical axis
      if (noise && rng) depth += noise->axialSigma(depth) * gauss(*rng);
      out.depth[static_cast<std::size_t>(v) * K.width + u] = static_cast<float>(depth);
    }
}

CameraPose lookingPose(const Vec3& position, double yaw, double pitch) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const Vec3 z(cp * cy, cp * sy, -sp);  // forward
  const Vec3 x(sy, -cy, 0.0);           // right
  const Vec3 y = z.cross(x);            // down
  CameraPose p;
  p.rotation.col(0) = x;
  p.rotation.col(1) = y;
  p.rotation.col(2) = z;
  p.translation = position;
  return p;
}

}  // namespace wos::perception
