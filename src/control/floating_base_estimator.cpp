#include "wos/control/floating_base_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wos::control {

namespace {

// Exp of the rotation vector phi [rad]: the rotation by |phi| about phi / |phi|.
Eigen::Matrix3d expMap(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

// The quaternion (w, x, y, z) of r, written into q at offset 3 (KinematicModel's layout).
void writeQuaternion(const Eigen::Matrix3d& r, Eigen::VectorXd& q) {
  Eigen::Quaterniond quat(r);
  quat.normalize();
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();  // a unique sign: w >= 0
  q(3) = quat.w();
  q(4) = quat.x();
  q(5) = quat.y();
  q(6) = quat.z();
}

// The rotation of the quaternion (w, x, y, z) at offset 3 of q.
Eigen::Matrix3d readQuaternion(const Eigen::VectorXd& q) {
  Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  if (!(quat.norm() > 1e-9)) throw std::invalid_argument("FloatingBaseEstimator: zero quaternion");
  quat.normalize();
  return quat.toRotationMatrix();
}

Frame soleFrameOf(std::size_t i) {
  return i == 0 ? Frame::LeftSole : Frame::RightSole;
}

}  // namespace

FloatingBaseEstimator::FloatingBaseEstimator(KinematicModel& model,
                                             const FloatingBaseEstimatorSettings& settings)
    : model_(model),
      settings_(settings),
      q_(Eigen::VectorXd::Zero(model.nq())),
      comJacobian_(Eigen::MatrixXd::Zero(3, model.nv())),
      soleJacobian_(Eigen::MatrixXd::Zero(6, model.nv())),
      rates_(Eigen::VectorXd::Zero(model.nv())) {
  const FloatingBaseEstimatorSettings& s = settings_;
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!(s.attitudeGain >= 0.0) || !(s.biasGain >= 0.0) || !(s.maxBias >= 0.0) ||
      !(s.startupGain >= 0.0) || !(s.startupTime >= 0.0) || !positive(s.accelerationGate) ||
      !positive(s.accelerationNoise) || !positive(s.odometryNoise) ||
      !(s.odometryVelocityNoise >= 0.0) || !std::isfinite(s.odometryVelocityNoise) ||
      !positive(s.initialPositionSigma) || !positive(s.initialVelocitySigma) ||
      !positive(s.gravity)) {
    throw std::invalid_argument("FloatingBaseEstimator: gains >= 0, noises and g > 0 required");
  }
  if (model.nq() != model.nv() + 1 || model.jointCount() < 0)
    throw std::invalid_argument("FloatingBaseEstimator: not a floating-base model");
  // The IMU (Frame::Pelvis) must be the base frame: check at two base poses.
  for (int trial = 0; trial < 2; ++trial) {
    q_.setZero();
    const Eigen::Matrix3d r =
        trial == 0 ? Eigen::Matrix3d::Identity() : expMap(Vec3(0.3, -0.2, 0.5));
    q_.head<3>() = trial == 0 ? Vec3::Zero() : Vec3(0.4, -0.3, 0.9);
    writeQuaternion(r, q_);
    model_.setConfiguration(q_);
    const Pose pelvis = model_.framePose(Frame::Pelvis);
    if ((pelvis.position - q_.head<3>()).norm() > 1e-9 || (pelvis.rotation - r).norm() > 1e-9)
      throw std::invalid_argument("FloatingBaseEstimator: Frame::Pelvis is not the base frame");
  }
  state_.q = Eigen::VectorXd::Zero(model.nq());
  state_.v = Eigen::VectorXd::Zero(model.nv());
}

void FloatingBaseEstimator::reset(double time, const Eigen::VectorXd& q0,
                                  const std::array<bool, 2>& contact) {
  if (q0.size() != model_.nq()) throw std::invalid_argument("FloatingBaseEstimator: q0 size");
  time_ = time;
  resetTime_ = time;
  position_ = q0.head<3>();
  rotation_ = readQuaternion(q0);
  velocity_.setZero();
  bias_.setZero();
  omega_.setZero();
  cov_.setZero();
  cov_(0, 0) = settings_.initialPositionSigma * settings_.initialPositionSigma;
  cov_(1, 1) = settings_.initialVelocitySigma * settings_.initialVelocitySigma;
  const auto joints = q0.tail(model_.jointCount());
  q_.head<3>() = position_;
  writeQuaternion(rotation_, q_);
  q_.tail(model_.jointCount()) = joints;
  model_.setConfiguration(q_);
  for (std::size_t i = 0; i < 2; ++i) {
    anchored_[i] = contact[i];
    anchor_[i] = model_.framePose(soleFrameOf(i)).position;
  }
  odometry_ = position_;
  odometryVelocity_.setZero();
  initialised_ = true;
  state_.q = q_;
  state_.v.setZero();
  state_.time = time;
  state_.com = model_.com();
  state_.comVelocity.setZero();
}

void FloatingBaseEstimator::setOrientation(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond quat(r);
  quat.normalize();
  rotation_ = quat.toRotationMatrix();
}

void FloatingBaseEstimator::setFootAnchor(Foot foot, const Vec3& position) {
  anchor_[index(foot)] = position;
  anchored_[index(foot)] = true;
}

void FloatingBaseEstimator::translate(const Vec3& d) {
  position_ += d;
  odometry_ += d;
  for (std::size_t i = 0; i < 2; ++i) anchor_[i] += d;
  q_.head<3>() += d;
  if (state_.q.size() >= 3) state_.q.head<3>() += d;
  state_.com += d;
}

void FloatingBaseEstimator::rotateYaw(double angle, const Vec3& pivot) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  const auto about = [&](const Vec3& p) -> Vec3 { return pivot + turn * (p - pivot); };
  position_ = about(position_);
  odometry_ = about(odometry_);
  for (std::size_t i = 0; i < 2; ++i) anchor_[i] = about(anchor_[i]);
  velocity_ = turn * velocity_;
  odometryVelocity_ = turn * odometryVelocity_;
  setOrientation(turn * rotation_);
  q_.head<3>() = position_;
  writeQuaternion(rotation_, q_);
  if (state_.q.size() >= 7) {
    state_.q.head<3>() = position_;
    writeQuaternion(rotation_, state_.q);
  }
  // The free joint's linear velocity is in the world frame, its angular one in the base frame.
  if (state_.v.size() >= 3) state_.v.head<3>() = turn * state_.v.head<3>();
  state_.com = about(state_.com);
  state_.comVelocity = turn * state_.comVelocity;
}

void FloatingBaseEstimator::writeConfiguration(const Eigen::VectorXd& jointPosition) {
  q_.head<3>() = position_;
  writeQuaternion(rotation_, q_);
  q_.tail(model_.jointCount()) = jointPosition;
}

void FloatingBaseEstimator::update(double time, const ImuReading& imu,
                                   const Eigen::VectorXd& jointPosition,
                                   const Eigen::VectorXd& jointVelocity,
                                   const std::array<bool, 2>& contact) {
  if (!initialised_) throw std::logic_error("FloatingBaseEstimator: update before reset");
  const int nj = model_.jointCount();
  if (jointPosition.size() != nj || jointVelocity.size() != nj)
    throw std::invalid_argument("FloatingBaseEstimator: encoder vector size");
  const FloatingBaseEstimatorSettings& s = settings_;
  const double dt = time - time_;
  const Vec3 gravity(0.0, 0.0, -s.gravity);
  if (dt > 0.0) {
    // 1. Attitude (explicit complementary filter).
    const Vec3& f = imu.specificForce;
    const double norm = f.norm();
    Vec3 e = Vec3::Zero();
    if (norm > 1e-6) {
      const double w = std::max(0.0, 1.0 - std::abs(norm - s.gravity) / s.accelerationGate);
      const Vec3 up = f / norm;
      const Vec3 upHat = rotation_.row(2).transpose();  // R^T e_z
      e = w * up.cross(upHat);
    }
    const bool startup = time - resetTime_ <= s.startupTime;
    const double kp = startup ? s.startupGain : s.attitudeGain;
    const double ki = startup ? 0.0 : s.biasGain;
    bias_ -= ki * dt * e;
    bias_ = bias_.cwiseMax(Vec3::Constant(-s.maxBias)).cwiseMin(Vec3::Constant(s.maxBias));
    omega_ = imu.angularVelocity - bias_;
    Eigen::Quaterniond quat(rotation_ * expMap(dt * (omega_ + kp * e)));
    quat.normalize();
    rotation_ = quat.toRotationMatrix();
    // 3. Kalman prediction with the accelerometer as input.
    const Vec3 a = rotation_ * f + gravity;
    position_ += dt * velocity_ + 0.5 * dt * dt * a;
    velocity_ += dt * a;
    Eigen::Matrix2d transition;
    transition << 1.0, dt, 0.0, 1.0;
    const double qa = s.accelerationNoise * s.accelerationNoise;
    Eigen::Matrix2d noise;
    noise << qa * dt * dt * dt / 3.0, qa * dt * dt / 2.0, qa * dt * dt / 2.0, qa * dt;
    cov_ = transition * cov_ * transition.transpose() + noise;
    time_ = time;
  } else {
    omega_ = imu.angularVelocity - bias_;
  }
  // 2. Leg odometry on the model at the predicted pose.
  writeConfiguration(jointPosition);
  model_.setConfiguration(q_);
  const Vec3 modelBase = position_;
  Vec3 sum = Vec3::Zero();
  Vec3 velocitySum = Vec3::Zero();
  int feet = 0;
  rates_.head<3>().setZero();
  rates_.segment<3>(3) = omega_;
  rates_.tail(nj) = jointVelocity;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!contact[i]) {
      anchored_[i] = false;
      continue;
    }
    const Vec3 sole = model_.framePose(soleFrameOf(i)).position;
    if (!anchored_[i]) {  // touch-down: latch the sole where the estimate has it
      anchor_[i] = sole;
      anchored_[i] = true;
    }
    sum += anchor_[i] - (sole - modelBase);
    model_.frameJacobian(soleFrameOf(i), soleJacobian_);
    velocitySum -= soleJacobian_.topRows<3>() * rates_;
    ++feet;
  }
  // 3. Kalman updates with the odometry position and velocity (once per instant: a repeated time
  // only refreshes the kinematics and the latches).
  if (feet > 0) {
    odometry_ = sum / feet;
    odometryVelocity_ = velocitySum / feet;
  }
  if (feet > 0 && dt > 0.0) {
    measure(0, odometry_, s.odometryNoise);
    if (s.odometryVelocityNoise > 0.0) measure(1, odometryVelocity_, s.odometryVelocityNoise);
  } else if (feet == 0) {
    odometry_ = position_;
    odometryVelocity_ = velocity_;
  }
  q_.head<3>() = position_;
  state_.q = q_;
  // The model was set at modelBase: a translation of the base moves the CoM with it and leaves
  // the CoM Jacobian unchanged.
  state_.com = model_.com() + (position_ - modelBase);
  finishState(time, jointVelocity);
}

void FloatingBaseEstimator::measure(int component, const Vec3& z, double sigma) {
  // H = e_component^T on x = (p, v): K = P H^T / (H P H^T + sigma^2), x <- x + K (z - H x),
  // P <- (I - K H) P, per axis with the shared P.
  const double innovationVariance = cov_(component, component) + sigma * sigma;
  const Eigen::Vector2d gain = cov_.col(component) / innovationVariance;
  const Vec3 innovation = z - (component == 0 ? position_ : velocity_);
  position_ += gain(0) * innovation;
  velocity_ += gain(1) * innovation;
  const Eigen::Matrix2d cov = cov_;
  cov_ -= gain * cov.row(component);
}

void FloatingBaseEstimator::finishState(double time, const Eigen::VectorXd& jointVelocity) {
  state_.time = time;
  state_.v.head<3>() = velocity_;
  state_.v.segment<3>(3) = omega_;
  state_.v.tail(model_.jointCount()) = jointVelocity;
  model_.comJacobian(comJacobian_);
  state_.comVelocity.noalias() = comJacobian_ * state_.v;
}

}  // namespace wos::control
