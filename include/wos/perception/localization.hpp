#pragma once
/// @file localization.hpp
/// Localization (paper Sec. 3.4, assumption A3): the module that estimates the pose of the head
/// camera frame. The rest of the system uses only the estimate. Two implementations are provided:
/// ground truth, and ground truth corrupted by a drifting bias and white noise (what a visual SLAM
/// system such as RTAB-Map, not packaged in Debian, would deliver). A SLAM library plugs in here.

#include <random>

#include "wos/perception/depth_camera.hpp"

namespace wos::perception {

/// Estimates the camera pose at time t from what the robot senses.
class Localization {
 public:
  virtual ~Localization() = default;
  /// The estimate s_hat of the camera pose at time t [s], given the simulator's true pose (which a
  /// real implementation would not see; implementations decide what they use of it).
  virtual CameraPose estimate(const CameraPose& truth, double t) = 0;
};

/// Perfect localization: the estimate is the true pose.
class GroundTruthLocalization final : public Localization {
 public:
  /// Returns `truth`.
  CameraPose estimate(const CameraPose& truth, double t) override;
};

/// Parameters of the drifting localization.
struct DriftParams {
  double positionRandomWalk = 0.002;  ///< bias growth, sigma per sqrt(s) on x, y, z [m/sqrt(s)]
  double yawRandomWalk = 0.002;       ///< yaw bias growth [rad/sqrt(s)]
  double positionNoise = 0.003;       ///< white noise on each estimate, per axis [m]
  double yawNoise = 0.002;            ///< white noise on the yaw [rad]
  unsigned seed = 1;                  ///< RNG seed (deterministic runs)
};

/// Ground truth plus a random-walk bias (drift, integrated between calls) and white noise. The bias
/// rotates the pose about the world z axis through the true position, then translates it.
class DriftingLocalization final : public Localization {
 public:
  /// A drifting estimator starting with zero bias at t = 0.
  explicit DriftingLocalization(DriftParams params = {});
  /// The true pose with the current bias and fresh noise.
  CameraPose estimate(const CameraPose& truth, double t) override;
  /// Current position bias [m].
  const Vec3& positionBias() const { return positionBias_; }
  /// Current yaw bias [rad].
  double yawBias() const { return yawBias_; }

 private:
  DriftParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Vec3 positionBias_ = Vec3::Zero();
  double yawBias_ = 0.0;
  double lastTime_ = 0.0;
};

}  // namespace wos::perception
