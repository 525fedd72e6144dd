#include "wos/sim/robot_sensors.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace wos::sim {

namespace {

using RowMatrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// SplitMix64: decorrelated seeds for the four streams from one user seed.
std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  return splitMix(splitMix(seed) + stream);
}

double quantise(double x, double step) {
  return step > 0.0 ? step * std::round(x / step) : x;
}

Eigen::Matrix3d quaternionMatrix(const mjtNum* q) {
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  quat.normalize();
  return quat.toRotationMatrix();
}

}  // namespace

double RobotSensors::Normal::operator()() {
  if (hasSpare_) {
    hasSpare_ = false;
    return spare_;
  }
  // Two uniforms in (0, 1] from the engine's top 53 bits.
  constexpr double scale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * scale;
  const double u2 = static_cast<double>(engine_() >> 11) * scale;
  const double r = std::sqrt(-2.0 * std::log(u1));
  constexpr double twoPi = 6.283185307179586;
  spare_ = r * std::sin(twoPi * u2);
  hasSpare_ = true;
  return r * std::cos(twoPi * u2);
}

RobotSensors::RobotSensors(const Simulation& sim, const RobotSensorsOptions& options)
    : sim_(sim),
      options_(options),
      gyroRandom_(streamSeed(options.seed, 0)),
      accelRandom_(streamSeed(options.seed, 1)),
      encoderRandom_(streamSeed(options.seed, 2)),
      wrenchRandom_(streamSeed(options.seed, 3)) {
  const SensorNoise& n = options_.noise;
  for (const double x : {n.gyroNoiseDensity, n.gyroBiasRandomWalk, n.gyroBias, n.accelNoiseDensity,
                         n.accelBiasRandomWalk, n.accelBias, n.encoderResolution, n.encoderNoise,
                         n.forceNoise, n.momentNoise, n.forceBias, n.momentBias}) {
    if (!(x >= 0.0) || !std::isfinite(x))
      throw std::invalid_argument("RobotSensors: noise figures must be finite and >= 0");
  }
  if (!(options_.samplePeriod > 0.0) || !(options_.encoderRateCutoff >= 0.0))
    throw std::invalid_argument("RobotSensors: samplePeriod > 0 and encoderRateCutoff >= 0");
  const RobotLayout& layout = sim.layout();
  imuSite_ = layout.frameSite[static_cast<std::size_t>(control::Frame::Pelvis)];
  if (sim.model()->site_bodyid[imuSite_] != layout.rootBody)
    throw std::invalid_argument("RobotSensors: the IMU site must be on the floating base");
  soleSite_[0] = layout.frameSite[static_cast<std::size_t>(control::Frame::LeftSole)];
  soleSite_[1] = layout.frameSite[static_cast<std::size_t>(control::Frame::RightSole)];
  const auto nj = static_cast<Eigen::Index>(layout.jointCount);
  previousAngle_ = Eigen::VectorXd::Zero(nj);
  previousTrueAngle_ = Eigen::VectorXd::Zero(nj);
  rate_ = Eigen::VectorXd::Zero(nj);
  trueRate_ = Eigen::VectorXd::Zero(nj);
  truth_.jointPosition = Eigen::VectorXd::Zero(nj);
  truth_.jointVelocity = Eigen::VectorXd::Zero(nj);
  drawBiases();
}

void RobotSensors::drawBiases() {
  const SensorNoise& n = options_.noise;
  gyroBias_ = n.gyroBias * gyroRandom_.vec3();
  accelBias_ = n.accelBias * accelRandom_.vec3();
  for (control::FootWrench& w : wrenchBias_) {
    w.force = n.forceBias * wrenchRandom_.vec3();
    w.moment = n.momentBias * wrenchRandom_.vec3();
  }
}

void RobotSensors::reset() {
  gyroRandom_ = Normal(streamSeed(options_.seed, 0));
  accelRandom_ = Normal(streamSeed(options_.seed, 1));
  encoderRandom_ = Normal(streamSeed(options_.seed, 2));
  wrenchRandom_ = Normal(streamSeed(options_.seed, 3));
  drawBiases();
  hasPrevious_ = false;
  acceleration_.setZero();
  rate_.setZero();
  trueRate_.setZero();
}

void RobotSensors::read(control::SensorReadings& out) {
  const mjModel* m = sim_.model();
  const mjData* d = sim_.data();
  const SensorNoise& n = options_.noise;
  const int nj = sim_.layout().jointCount;
  if (out.jointPosition.size() != nj) out.jointPosition.resize(nj);
  if (out.jointVelocity.size() != nj) out.jointVelocity.resize(nj);
  const double time = d->time;
  const double dt = hasPrevious_ ? time - previousTime_ : 0.0;
  const bool advanced = hasPrevious_ && dt > 0.0;

  // IMU truth from the current qpos/qvel (free joint: world linear velocity of the body origin,
  // body-frame angular velocity).
  const Eigen::Matrix3d base = quaternionMatrix(d->qpos + 3);
  const Eigen::Matrix3d local = quaternionMatrix(m->site_quat + 4 * imuSite_);
  const Vec3 offset(m->site_pos[3 * imuSite_], m->site_pos[3 * imuSite_ + 1],
                    m->site_pos[3 * imuSite_ + 2]);
  const Vec3 omegaBody(d->qvel[3], d->qvel[4], d->qvel[5]);
  const Vec3 velocity = Vec3(d->qvel[0], d->qvel[1], d->qvel[2]) + base * omegaBody.cross(offset);
  const Eigen::Matrix3d imu = base * local;
  const Vec3 gravity(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  if (advanced) {
    acceleration_ = (velocity - previousVelocity_) / dt;
  } else if (!hasPrevious_) {
    acceleration_.setZero();
  }
  truth_.time = time;
  truth_.imu.angularVelocity = local.transpose() * omegaBody;
  truth_.imu.specificForce = imu.transpose() * (acceleration_ - gravity);

  // IMU noise: bias random walk over the elapsed time, white noise at the nominal rate.
  const double root = 1.0 / std::sqrt(options_.samplePeriod);
  const double walk = advanced ? std::sqrt(dt) : 0.0;
  gyroBias_ += n.gyroBiasRandomWalk * walk * gyroRandom_.vec3();
  accelBias_ += n.accelBiasRandomWalk * walk * accelRandom_.vec3();
  out.time = time;
  out.imu.angularVelocity =
      truth_.imu.angularVelocity + gyroBias_ + n.gyroNoiseDensity * root * gyroRandom_.vec3();
  out.imu.specificForce =
      truth_.imu.specificForce + accelBias_ + n.accelNoiseDensity * root * accelRandom_.vec3();

  // Encoders.
  const double cutoff = options_.encoderRateCutoff;
  const double alpha =
      cutoff > 0.0 && advanced ? dt / (dt + 1.0 / (2.0 * 3.141592653589793 * cutoff)) : 1.0;
  for (int j = 0; j < nj; ++j) {
    const double angle = d->qpos[7 + j];
    const double measured =
        quantise(angle + n.encoderNoise * encoderRandom_(), n.encoderResolution);
    if (advanced) {
      rate_(j) += alpha * ((measured - previousAngle_(j)) / dt - rate_(j));
      trueRate_(j) += alpha * ((angle - previousTrueAngle_(j)) / dt - trueRate_(j));
    }
    previousAngle_(j) = measured;
    previousTrueAngle_(j) = angle;
    out.jointPosition(j) = measured;
    truth_.jointPosition(j) = angle;
  }
  out.jointVelocity = rate_;
  truth_.jointVelocity = trueRate_;

  // Force/torque in the sole frames.
  const ContactReport contacts = sim_.contacts();
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Map<const RowMatrix3> sole(d->site_xmat + 9 * soleSite_[k]);
    control::FootWrench& t = truth_.feet[k];
    t.force = sole.transpose() * contacts.footForce[k];
    t.moment = sole.transpose() * contacts.footMoment[k];
    out.feet[k].force = t.force + wrenchBias_[k].force + n.forceNoise * wrenchRandom_.vec3();
    out.feet[k].moment = t.moment + wrenchBias_[k].moment + n.momentNoise * wrenchRandom_.vec3();
  }

  hasPrevious_ = true;
  previousTime_ = time;
  previousVelocity_ = velocity;
}

}  // namespace wos::sim
