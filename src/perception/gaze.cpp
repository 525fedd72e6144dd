#include "wos/perception/gaze.hpp"

#include <Eigen/Dense>

namespace wos::perception {

std::optional<Eigen::Vector2d> imageFeature(const CameraPose& pose, const Vec3& point) {
  const Eigen::Vector3d pc = pose.rotation.transpose() * (point - pose.translation);
  if (pc.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d(pc.x() / pc.z(), pc.y() / pc.z());
}

Eigen::Vector3d gazeAngularVelocity(const CameraPose& pose, const Vec3& target,
                                    const GazeParams& params) {
  const auto s = imageFeature(pose, target);
  if (!s) return Eigen::Vector3d::Zero();
  const double x = s->x(), y = s->y();
  Eigen::Matrix2d L;
  L << x * y, -(1.0 + x * x), 1.0 + y * y, -x * y;
  const double det = L.determinant();
  if (std::abs(det) < 1e-9) return Eigen::Vector3d::Zero();
  Eigen::Vector2d w = -params.gain * L.inverse() * (*s);
  const double n = w.norm();
  if (n > params.maxRate) w *= params.maxRate / n;
  return {w.x(), w.y(), 0.0};
}

}  // namespace wos::perception
