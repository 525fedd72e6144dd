#pragma once
/// @file floating_base_estimator.hpp
/// A kinematic-inertial estimator of the floating base (docs/sensing.md, "Floating-base
/// estimator"): what the controller can know of the base pose and velocity from the pelvis IMU,
/// the joint encoders and the feet's contact flags, with no external localization.
///
/// Notation: R the base orientation (world from base), p the base origin [m], v its velocity
/// (world) [m/s], omega_m and f_m the gyro [rad/s] and accelerometer [m/s^2] readings in the base
/// frame, g = (0, 0, -g) [m/s^2], e_z = (0, 0, 1), dt the time since the previous update [s].
/// The IMU frame must be the base frame (Frame::Pelvis at the base origin with its axes; checked
/// at construction).
///
/// 1. Attitude: an explicit complementary filter on SO(3) (Mahony, Hamel, Pflimlin, IEEE TAC
///    2008) with the accelerometer as the gravity reference:
///      u = f_m / |f_m| (measured up, base frame),  u_hat = R^T e_z (estimated up),
///      e = w (u x u_hat),  w = max(0, 1 - ||f_m| - g| / accelerationGate) (impacts and fast
///      motion weigh less),
///      b <- b - k_I e dt (gyro bias),  omega = omega_m - b,
///      R <- R Exp((omega + k_P e) dt).
///    For the first startupTime after reset() k_P is startupGain and k_I zero. e is
///    perpendicular to the up direction: roll and pitch converge (linearised about a still robot,
///    the tilt error delta obeys delta'' + k_P delta' + k_I delta = 0; a constant gyro bias b
///    leaves |delta| <= |b_horizontal| / k_P before k_I removes it) and yaw is the integral of the
///    gyro: a bias's world-vertical part b_z makes it drift by b_z t [rad]. The base's linear
///    acceleration is taken for gravity: a horizontal acceleration a_h tilts the reference by
///    ~a_h / g, attenuated by the filter (at frequency w_f the tilt error is ~(a_h / g) k_P / w_f).
/// 2. Leg odometry: a foot in contact is fixed in the world. At its touch-down (its flag turning
///    true) its sole position s_i is latched from the current estimate. With the kinematic model
///    set to q = (p, R, joint angles), the sole's offset d_i = p_sole,i(q) - p (= R r_i(joints))
///    gives one measurement of the base position per foot in contact, z_i = s_i - d_i; z is
///    their mean.
/// 3. Fusion, a linear Kalman filter per world axis on x = (p, v) with the accelerometer as input:
///      a = R f_m + g,
///      predict:  p <- p + v dt + a dt^2 / 2,  v <- v + a dt,
///                P <- F P F^T + q_a^2 [dt^3/3, dt^2/2; dt^2/2, dt] (F = [1, dt; 0, 1]),
///      update (a foot in contact): K = P H^T / (H P H^T + sigma_p^2), H = [1, 0],
///                x <- x + K (z - p),  P <- (I - K H) P.
///    and (a foot in contact) the leg-kinematics velocity: the sole is still, so
///      v_z = -J_sole,lin(q) (0, omega, q_dot)   (the base velocity that keeps it still),
///    their mean a second measurement, H = [0, 1], noise sigma_v; without it the velocity would
///    be the derivative of the odometry through the gain K_2, which amplifies every jump of it.
///    The three axes share one covariance (isotropic noise). With no foot in contact the state is
///    only predicted.
/// Output: q = (p, quaternion of R, encoder angles), v = (v, omega (base frame), encoder rates) as
/// control::KinematicModel orders them, the CoM p_c(q) and its velocity J_c(q) v.
///
/// Allocation-free after construction.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "wos/control/kinematic_model.hpp"
#include "wos/control/sensor_readings.hpp"
#include "wos/control/state_estimator.hpp"

namespace wos::control {

/// Gains and noise figures of the floating-base estimator.
struct FloatingBaseEstimatorSettings {
  double attitudeGain = 0.5;  ///< k_P: roll/pitch correction by gravity [rad/s]
  double biasGain = 0.01;     ///< k_I: gyro bias integration [rad/s^2] (k_I << k_P^2 / 4)
  /// k_P for the first startupTime after reset(), k_I being 0 meanwhile: fast convergence of a
  /// poorly known initial orientation, for a robot that stands still then (the accelerometer is
  /// trusted 10 times more: a tilt rate k_P e moves the leg-odometry base by ~0.7 m x k_P e per
  /// second) [rad/s].
  double startupGain = 5.0;
  double startupTime = 0.0;  ///< duration of the start-up gain [s] (0: none)
  double maxBias = 0.05;     ///< bound on each component of the bias estimate [rad/s]
  /// ||f_m| - g| at which the gravity correction has faded to zero [m/s^2].
  double accelerationGate = 3.0;
  /// q_a: white acceleration noise of the prediction (accelerometer noise, its bias, the tilt
  /// error times g, unmodelled jerk) [m/s^2/sqrt(Hz)].
  double accelerationNoise = 0.5;
  /// sigma_p: noise of the leg-odometry base position (encoders, link lengths, foot rolling) [m].
  double odometryNoise = 0.002;
  /// sigma_v: noise of the leg-kinematics base velocity (encoder rates, servo deflection rates,
  /// a sole rolling on its edge) [m/s] (0: no velocity measurement).
  double odometryVelocityNoise = 0.05;
  double initialPositionSigma = 0.001;  ///< standard deviation of p at reset [m]
  double initialVelocitySigma = 0.01;   ///< standard deviation of v at reset [m/s]
  double gravity = kGravity;            ///< g [m/s^2]
};

/// Kinematic-inertial floating-base estimator. Per control step: update(), then estimate() or
/// state(). Not thread-safe; the kinematic model is used (its configuration set) at every update.
class FloatingBaseEstimator final : public StateEstimator {
 public:
  /// Uses `model` (not owned; must outlive this object) for the forward kinematics; throws
  /// std::invalid_argument on non-positive gains or noises, or if Frame::Pelvis is not the base
  /// frame. Call reset() before the first update().
  explicit FloatingBaseEstimator(KinematicModel& model,
                                 const FloatingBaseEstimatorSettings& settings = {});

  /// Starts from a known configuration q0 (nq) at `time` [s], at rest (v = 0, zero bias), the
  /// feet flagged in `contact` (left, right) latched where q0 puts them. Throws
  /// std::invalid_argument on a wrong size.
  void reset(double time, const Eigen::VectorXd& q0, const std::array<bool, 2>& contact);

  /// One control step at `time` [s] (> the previous one; an earlier or equal time only re-reads
  /// the kinematics and the contact flags, with no prediction or Kalman update): the IMU sample,
  /// the encoder angles [rad] and rates [rad/s] (jointCount each) and each foot's contact flag
  /// (left, right; a false -> true change latches that foot).
  void update(double time, const ImuReading& imu, const Eigen::VectorXd& jointPosition,
              const Eigen::VectorXd& jointVelocity, const std::array<bool, 2>& contact);
  /// The same from a SensorReadings (its time, IMU and encoders).
  void update(const SensorReadings& readings, const std::array<bool, 2>& contact) {
    update(readings.time, readings.imu, readings.jointPosition, readings.jointVelocity, contact);
  }

  /// Copies the latest estimate into `out` (sized on the first call, then allocation-free).
  void estimate(RobotStateEstimate& out) override { out = state_; }
  /// The latest estimate.
  const RobotStateEstimate& state() const { return state_; }

  /// The estimated base orientation R (world from base).
  const Eigen::Matrix3d& orientation() const { return rotation_; }
  /// The estimated base position p [m].
  const Vec3& position() const { return position_; }
  /// The estimated base velocity v (world) [m/s].
  const Vec3& velocity() const { return velocity_; }
  /// The gyro bias estimate b (base frame) [rad/s].
  const Vec3& gyroBias() const { return bias_; }
  /// Sets the gyro bias estimate (e.g. from a stand-still calibration) [rad/s].
  void setGyroBias(const Vec3& b) { bias_ = b; }
  /// Overrides the estimated orientation (e.g. a yaw from localization); keeps p, v.
  void setOrientation(const Eigen::Matrix3d& r);

  /// Whether a foot's sole position is latched (it was in contact at the last update).
  bool anchored(Foot foot) const { return anchored_[index(foot)]; }
  /// The latched world position s_i of a foot's sole centre [m] (meaningful if anchored()).
  const Vec3& footAnchor(Foot foot) const { return anchor_[index(foot)]; }
  /// Replaces a foot's latched sole position (e.g. z set to the known patch height, right after
  /// the update that latched it) [m]. It holds while the foot stays in contact; if the foot is in
  /// contact at the next update but was not latched yet, it is used instead of latching; if the
  /// foot is in the air then, it is dropped.
  void setFootAnchor(Foot foot, const Vec3& position);
  /// Moves the estimate's world by `d` [m] (a re-localization: the leg odometry's drift, measured
  /// by a localization, taken out): the base position, the leg-odometry position, the latched
  /// foot anchors and the state's q and CoM all shift by d; velocities and attitude stay.
  void translate(const Vec3& d);
  /// Turns the estimate's world by `angle` [rad] about the vertical through `pivot` [m] (a
  /// re-localization of the yaw: the gyro's and the leg odometry's yaw drift, measured by a
  /// localization, taken out): the base position, orientation and velocity, the leg-odometry
  /// position and velocity, the latched foot anchors and the state's q, v and CoM all turn.
  void rotateYaw(double angle, const Vec3& pivot);
  /// The leg-odometry base position z of the last update (the mean over the feet in contact) [m];
  /// the predicted p when no foot was in contact.
  const Vec3& odometryPosition() const { return odometry_; }
  /// The leg-kinematics base velocity v_z of the last update (the mean over the feet in contact)
  /// [m/s]; the predicted v when no foot was in contact.
  const Vec3& odometryVelocity() const { return odometryVelocity_; }
  /// The position variance P_11 of the filter (every axis) [m^2].
  double positionVariance() const { return cov_(0, 0); }
  /// The settings.
  const FloatingBaseEstimatorSettings& settings() const { return settings_; }

 private:
  static std::size_t index(Foot f) { return f == Foot::Left ? 0 : 1; }
  void writeConfiguration(const Eigen::VectorXd& jointPosition);
  void finishState(double time, const Eigen::VectorXd& jointVelocity);
  // One Kalman measurement z of the position (component 0) or the velocity (1), noise sigma.
  void measure(int component, const Vec3& z, double sigma);

  KinematicModel& model_;
  FloatingBaseEstimatorSettings settings_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Vec3 position_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  Vec3 bias_ = Vec3::Zero();
  Vec3 omega_ = Vec3::Zero();  // bias-corrected body angular velocity of the last update
  Eigen::Matrix2d cov_ = Eigen::Matrix2d::Zero();
  std::array<bool, 2> anchored_{false, false};
  std::array<Vec3, 2> anchor_{Vec3::Zero(), Vec3::Zero()};
  Vec3 odometry_ = Vec3::Zero();
  Vec3 odometryVelocity_ = Vec3::Zero();
  double time_ = 0.0;
  double resetTime_ = 0.0;
  bool initialised_ = false;
  Eigen::VectorXd q_;             // scratch configuration (nq)
  Eigen::MatrixXd comJacobian_;   // 3 x nv
  Eigen::MatrixXd soleJacobian_;  // 6 x nv
  Eigen::VectorXd rates_;         // scratch generalised velocity (nv)
  RobotStateEstimate state_;
};

}  // namespace wos::control
