#include "wos/perception/localization.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace wos::perception {

CameraPose GroundTruthLocalization::estimate(const CameraPose& truth, double) {
  return truth;
}

DriftingLocalization::DriftingLocalization(DriftParams params)
    : params_(params), rng_(params.seed) {}

CameraPose DriftingLocalization::estimate(const CameraPose& truth, double t) {
  const double dt = std::max(0.0, t - lastTime_);
  lastTime_ = std::max(lastTime_, t);
  const double s = std::sqrt(dt);
  for (int i = 0; i < 3; ++i) positionBias_[i] += params_.positionRandomWalk * s * gauss_(rng_);
  yawBias_ += params_.yawRandomWalk * s * gauss_(rng_);
  const double yaw = yawBias_ + params_.yawNoise * gauss_(rng_);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  CameraPose out;
  out.rotation = Rz * truth.rotation;
  out.translation = truth.translation + positionBias_;
  for (int i = 0; i < 3; ++i) out.translation[i] += params_.positionNoise * gauss_(rng_);
  return out;
}

}  // namespace wos::perception
