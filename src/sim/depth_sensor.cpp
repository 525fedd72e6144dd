#include "wos/sim/depth_sensor.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "wos/core/error.hpp"

namespace wos::sim {

namespace {

// The rays see the world's geom group only.
constexpr mjtByte kRayGroups[mjNGROUP] = {1, 0, 0, 0, 0, 0};
static_assert(kWorldGeomGroup == 0 && mjNGROUP == 6);

constexpr int kCullBox = 0, kCullSphere = 1, kNeverCull = 2;

std::string valueText(const char* what, double value) {
  return std::string("DepthSensor: ") + what + " = " + std::to_string(value);
}

// The geoms mj_ray(..., kRayGroups, flg_static = 1, bodyexclude = -1, ...) considers (its
// ray_eliminate): visible ones (alpha > 0) of the world group, planes and height fields always.
bool rayCanHit(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  const float alpha = mat >= 0 ? m->mat_rgba[4 * mat + 3] : m->geom_rgba[4 * g + 3];
  if (alpha == 0.0f) return false;
  if (m->geom_type[g] == mjGEOM_PLANE || m->geom_type[g] == mjGEOM_HFIELD) return true;
  return std::clamp(m->geom_group[g], 0, mjNGROUP - 1) == kWorldGeomGroup;
}

// Distance along vec (in units of |vec|) to geom g, -1 if missed: the per-geom test of mj_ray.
mjtNum rayGeom(const mjModel* m, const mjData* d, int g, const mjtNum* pnt, const mjtNum* vec) {
  switch (m->geom_type[g]) {
    case mjGEOM_MESH:
      return mj_rayMesh(m, d, g, pnt, vec);
    case mjGEOM_HFIELD:
      return mj_rayHfield(m, d, g, pnt, vec);
    default:
      return mju_rayGeom(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_size + 3 * g, pnt, vec,
                         m->geom_type[g]);
  }
}

}  // namespace

DepthSensor::DepthSensor(const Simulation& sim, const std::string& cameraName, int width,
                         int height, double minRange, double maxRange)
    : width_(width), height_(height), minRange_(minRange), maxRange_(maxRange) {
  const mjModel* m = sim.model();
  camera_ = mj_name2id(m, mjOBJ_CAMERA, cameraName.c_str());
  if (camera_ < 0) {
    // A robot's camera is named by its profile: the error points there.
    throw InputError(sim.profile().source(), "camera",
                     "the robot model" +
                         (sim.profile().model.empty() ? "" : " (" + sim.profile().model + ")") +
                         " has no <camera> of that name (a profile can add one: camera: {name, "
                         "body, pos, quat or xyaxes, vertical_fov}; docs/robot.md)",
                     "'" + cameraName + "'");
  }
  if (width < 1 || width > 8192) {
    throw std::runtime_error(valueText("width [px]", width) + " must lie in [1, 8192]");
  }
  if (height < 1 || height > 8192) {
    throw std::runtime_error(valueText("height [px]", height) + " must lie in [1, 8192]");
  }
  if (!(std::isfinite(minRange) && minRange >= 0.0)) {
    throw std::runtime_error(valueText("minRange [m]", minRange) + " must be finite and >= 0");
  }
  if (!(std::isfinite(maxRange) && maxRange > minRange)) {
    throw std::runtime_error(valueText("maxRange [m]", maxRange) +
                             " must be finite and > minRange");
  }
  const int firstRobotBody = sim.layout().firstRobotBody;
  for (int g = 0; g < m->ngeom; ++g) {
    const bool robot = m->geom_bodyid[g] >= firstRobotBody;
    if (robot && rayCanHit(m, g)) {
      const char* name = mj_id2name(m, mjOBJ_GEOM, g);
      throw std::runtime_error(std::string("DepthSensor: robot geom '") + (name ? name : "?") +
                               "' (#" + std::to_string(g) + ") is in the world's geom group " +
                               std::to_string(kWorldGeomGroup) +
                               ": the depth camera would see the robot (give the robot's geoms "
                               "group=\"1\")");
    }
    if (robot || !rayCanHit(m, g)) continue;
    worldGeoms_.push_back(g);
    const int type = m->geom_type[g];
    cullKind_.push_back(type == mjGEOM_BOX                                ? kCullBox
                        : (type == mjGEOM_PLANE || type == mjGEOM_HFIELD) ? kNeverCull
                                                                          : kCullSphere);
  }
  centre_.resize(worldGeoms_.size());
  halfAxes_.resize(worldGeoms_.size());
  candidates_.resize(worldGeoms_.size());
  // MuJoCo's fovy is in degrees; square pixels, principal point at the image centre (the same as
  // perception::CameraIntrinsics::fromVerticalFov).
  fovy_ = m->cam_fovy[camera_] * std::numbers::pi / 180.0;
  fy_ = 0.5 * height / std::tan(0.5 * fovy_);
  fx_ = fy_;
  cx_ = 0.5 * width;
  cy_ = 0.5 * height;
  rays_.resize(2 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::size_t i = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      rays_[i++] = (u + 0.5 - cx_) / fx_;
      rays_[i++] = (v + 0.5 - cy_) / fy_;
    }
  }
}

void DepthSensor::opticalPose(const Simulation& sim, Eigen::Matrix3d& rotation,
                              Eigen::Vector3d& translation) const {
  const mjData* d = sim.data();
  const mjtNum* x = d->cam_xmat + 9 * camera_;  // row-major; columns: camera x, y (up), z (back)
  const mjtNum* p = d->cam_xpos + 3 * camera_;
  for (int r = 0; r < 3; ++r) {
    rotation(r, 0) = x[3 * r];
    rotation(r, 1) = -x[3 * r + 1];  // optical y is down
    rotation(r, 2) = -x[3 * r + 2];  // optical z looks forward
    translation(r) = p[r];
  }
}

void DepthSensor::captureReference(const Simulation& sim, float* out) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  opticalPose(sim, R, t);
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  const mjtNum origin[3] = {t.x(), t.y(), t.z()};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  for (std::size_t i = 0; i < n; ++i) {
    // The pixel's ray with unit optical z: mj_ray's distance in units of |vec| is then the depth.
    const Eigen::Vector3d vec = R * Eigen::Vector3d(rays_[2 * i], rays_[2 * i + 1], 1.0);
    int geom = -1;
    const mjtNum depth = mj_ray(m, d, origin, vec.data(), kRayGroups, 1, -1, &geom);
    out[i] =
        (geom >= 0 && depth >= minRange_ && depth <= maxRange_) ? static_cast<float>(depth) : nan;
  }
}

void DepthSensor::capture(const Simulation& sim, float* out) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  opticalPose(sim, R, t);
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  const mjtNum origin[3] = {t.x(), t.y(), t.z()};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Each world geom in the optical frame: its centre and (boxes) its half-axes.
  const Eigen::Matrix3d Rt = R.transpose();
  const std::size_t count = worldGeoms_.size();
  for (std::size_t k = 0; k < count; ++k) {
    const int g = worldGeoms_[k];
    const mjtNum* p = d->geom_xpos + 3 * g;
    centre_[k] = Rt * (Eigen::Vector3d(p[0], p[1], p[2]) - t);
    if (cullKind_[k] == kCullBox) {
      const mjtNum* x = d->geom_xmat + 9 * g;
      for (int j = 0; j < 3; ++j) {
        halfAxes_[k].col(j) =
            Rt * Eigen::Vector3d(x[j], x[3 + j], x[6 + j]) * m->geom_size[3 * g + j];
      }
    }
  }
  // The extent of geom k along the unit normal n (the support of the box or bounding sphere).
  const auto extent = [&](std::size_t k, const Eigen::Vector3d& n) {
    return cullKind_[k] == kCullBox ? (halfAxes_[k].transpose() * n).cwiseAbs().sum()
                                    : static_cast<double>(m->geom_rbound[worldGeoms_[k]]);
  };
  for (int v0 = 0; v0 < height_; v0 += kTile) {
    const int v1 = std::min(v0 + kTile, height_);
    for (int u0 = 0; u0 < width_; u0 += kTile) {
      const int u1 = std::min(u0 + kTile, width_);
      // The tile's view pyramid (through the pixels' outer edges): inward unit normals of its four
      // side planes through the optical centre, and the depth slab 0 <= z <= maxRange (no near
      // cut: a geom closer than minRange must still occlude, as in captureReference).
      const double xl = (u0 - cx_) / fx_, xr = (u1 - cx_) / fx_;
      const double yt = (v0 - cy_) / fy_, yb = (v1 - cy_) / fy_;
      const Eigen::Vector3d planes[4] = {
          Eigen::Vector3d(1, 0, -xl).normalized(), Eigen::Vector3d(-1, 0, xr).normalized(),
          Eigen::Vector3d(0, 1, -yt).normalized(), Eigen::Vector3d(0, -1, yb).normalized()};
      std::size_t candidates = 0;
      for (std::size_t k = 0; k < count; ++k) {
        bool keep = true;
        if (cullKind_[k] != kNeverCull) {
          const Eigen::Vector3d& c = centre_[k];
          const double ez = extent(k, Eigen::Vector3d::UnitZ());
          keep = c.z() + ez >= 0.0 && c.z() - ez <= maxRange_;
          for (int j = 0; j < 4 && keep; ++j) keep = planes[j].dot(c) + extent(k, planes[j]) >= 0.0;
        }
        if (keep) candidates_[candidates++] = worldGeoms_[k];
      }
      for (int v = v0; v < v1; ++v) {
        for (int u = u0; u < u1; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * width_ + u;
          const Eigen::Vector3d ray = R * Eigen::Vector3d(rays_[2 * i], rays_[2 * i + 1], 1.0);
          mjtNum best = -1.0;
          for (std::size_t c = 0; c < candidates; ++c) {
            const mjtNum dist = rayGeom(m, d, candidates_[c], origin, ray.data());
            if (dist >= 0.0 && (best < 0.0 || dist < best)) best = dist;
          }
          out[i] = (best >= minRange_ && best <= maxRange_) ? static_cast<float>(best) : nan;
        }
      }
    }
  }
}

}  // namespace wos::sim
