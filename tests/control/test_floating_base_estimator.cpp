#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "wos/control/contact_detector.hpp"
#include "wos/control/floating_base_estimator.hpp"
#include "wos/control/whole_body_ik.hpp"
#include "wos/core/angles.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/robot_sensors.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/sim/standing.hpp"
#include "wos_test_alloc.hpp"
#include "wos_test_worlds.hpp"

namespace wos::control {
namespace {

constexpr double kDt = 0.002;  // control period [s]
const Vec3 kGravityVector(0.0, 0.0, -kGravity);

Eigen::Matrix3d baseRotation(const Eigen::VectorXd& q) {
  return Eigen::Quaterniond(q(3), q(4), q(5), q(6)).normalized().toRotationMatrix();
}

// Angle between the estimated and the true up directions (roll/pitch error) [rad].
double tiltError(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  const double c = estimate.row(2).dot(truth.row(2));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// The vertical component of the world-frame rotation error R_est R_true^T (yaw error) [rad].
double yawError(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return rotationVector(estimate * truth.transpose()).z();
}

Eigen::Matrix3d rpy(const Vec3& a) {
  return (Eigen::AngleAxisd(a.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(a.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(a.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

// A smooth base motion starting at rest: p(t) = p0 + A (1 - cos(w t)) per axis, roll/pitch/yaw
// angles B (1 - cos(w_r t)) composed after the initial orientation.
struct BaseMotion {
  Vec3 p0 = Vec3::Zero();
  Eigen::Matrix3d r0 = Eigen::Matrix3d::Identity();
  Vec3 amplitude = Vec3::Zero();       // [m]
  double omega = 0.0;                  // [rad/s]
  Vec3 angleAmplitude = Vec3::Zero();  // roll, pitch, yaw [rad]
  double angleOmega = 0.0;             // [rad/s]

  Vec3 position(double t) const { return p0 + amplitude * (1.0 - std::cos(omega * t)); }
  Vec3 velocity(double t) const { return amplitude * omega * std::sin(omega * t); }
  Vec3 acceleration(double t) const { return amplitude * omega * omega * std::cos(omega * t); }
  Eigen::Matrix3d rotation(double t) const {
    return r0 * rpy(angleAmplitude * (1.0 - std::cos(angleOmega * t)));
  }
  // Body-frame angular velocity, vee(R^T R_dot) by central differences (error ~1e-10 rad/s).
  Vec3 angularVelocity(double t) const {
    const double h = 1e-5;
    const Eigen::Matrix3d w =
        rotation(t).transpose() * (rotation(t + h) - rotation(t - h)) / (2.0 * h);
    return Vec3(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
  }
};

// One instant of a synthetic motion with its true state and derivatives.
struct TruthSample {
  double t = 0.0;
  Eigen::VectorXd q;   // nq
  Eigen::VectorXd qd;  // joint rates
  Vec3 velocity = Vec3::Zero();
  Vec3 omega = Vec3::Zero();         // body frame
  Vec3 acceleration = Vec3::Zero();  // world
};

// Sensor errors of the synthetic tests: the default SensorNoise figures per 2 ms sample, and
// fixed turn-on biases of about their standard deviations.
struct SyntheticNoise {
  double gyroSigma = 0.0;     // [rad/s]
  double accelSigma = 0.0;    // [m/s^2]
  double encoderSigma = 0.0;  // [rad]
  double rateSigma = 0.0;     // [rad/s]
  Vec3 gyroBias = Vec3::Zero();
  Vec3 accelBias = Vec3::Zero();

  static SyntheticNoise realistic() {
    const sim::SensorNoise n;
    SyntheticNoise s;
    s.gyroSigma = n.gyroNoiseDensity / std::sqrt(kDt);
    s.accelSigma = n.accelNoiseDensity / std::sqrt(kDt);
    s.encoderSigma = std::hypot(n.encoderNoise, n.encoderResolution / std::sqrt(12.0));
    s.rateSigma = 0.01;
    s.gyroBias = Vec3(4e-4, -3e-4, 5e-4);
    s.accelBias = Vec3(0.02, -0.015, 0.02);
    return s;
  }
};

// The measured largest errors, in the test report (--gtest_output=xml), for docs/sensing.md.
template <typename E>
void recordErrors(const E& e) {
  ::testing::Test::RecordProperty("max_position_error_m", std::to_string(e.position));
  ::testing::Test::RecordProperty("max_velocity_error_m_s", std::to_string(e.velocity));
  ::testing::Test::RecordProperty("max_tilt_error_rad", std::to_string(e.tilt));
  ::testing::Test::RecordProperty("max_yaw_error_rad", std::to_string(e.yaw));
  ::testing::Test::RecordProperty("max_com_error_m", std::to_string(e.com));
  ::testing::Test::RecordProperty("max_com_velocity_error_m_s", std::to_string(e.comVelocity));
}

class FloatingBaseEstimatorTest : public ::testing::Test {
 protected:
  FloatingBaseEstimatorTest()
      : model_(sim::loadModelFromXml(sim::readTextFile(sim::defaultRobotModelPath()))),
        layout_(model_.get(), RobotProfile{}),
        truthKin_(model_.get(), layout_),
        estKin_(model_.get(), layout_) {
    Stance st;
    st.swing.foot = Foot::Right;
    st.swing.position = Vec3(0, -0.1, 0);
    st.support.foot = Foot::Left;
    st.support.position = Vec3(0, 0.1, 0);
    const sim::StandingResult r =
        sim::standingConfiguration(truthKin_, st, Vec3(0, 0, 0.757), RobotProfile{});
    EXPECT_TRUE(r.converged);
    q0_ = r.q;
    for (const char* name : {"L_HIP_Y", "L_HIP_R", "L_HIP_P", "L_KNEE_P", "L_ANKLE_P", "L_ANKLE_R"})
      leftLeg_.push_back(truthKin_.jointIndex(name));
  }

  // The waist swaying 3 cm forward, 4 cm sideways, 2 cm down at 0.5 Hz from q0, not turning.
  BaseMotion sway() const {
    BaseMotion m;
    m.p0 = q0_.head<3>();
    m.r0 = baseRotation(q0_);
    m.amplitude = Vec3(0.015, 0.02, -0.01);
    m.omega = kPi;
    return m;
  }

  // The motion with the left sole held at its pose in q0 by the left leg's joints (Newton's
  // method on the sole's 6-D error), every other joint at q0; samples every kDt over [0, duration].
  std::vector<TruthSample> leftFootFixed(const BaseMotion& m, double duration) {
    truthKin_.setConfiguration(q0_);
    const Pose target = truthKin_.framePose(Frame::LeftSole);
    const int n = static_cast<int>(std::lround(duration / kDt));
    std::vector<Eigen::VectorXd> qs;
    Eigen::VectorXd q = q0_;
    Eigen::MatrixXd j(6, truthKin_.nv());
    Eigen::Matrix<double, 6, 6> jl;
    for (int k = -1; k <= n + 1; ++k) {
      const double t = k * kDt;
      q.head<3>() = m.position(t);
      const Eigen::Quaterniond quat(m.rotation(t));
      q(3) = quat.w();
      q(4) = quat.x();
      q(5) = quat.y();
      q(6) = quat.z();
      for (int it = 0; it < 30; ++it) {
        truthKin_.setConfiguration(q);
        const Pose sole = truthKin_.framePose(Frame::LeftSole);
        Eigen::Matrix<double, 6, 1> e;
        e.head<3>() = target.position - sole.position;
        e.tail<3>() = rotationVector(target.rotation * sole.rotation.transpose());
        if (e.norm() < 1e-12) break;
        truthKin_.frameJacobian(Frame::LeftSole, j);
        for (int c = 0; c < 6; ++c) jl.col(c) = j.col(6 + leftLeg_[static_cast<std::size_t>(c)]);
        const Eigen::Matrix<double, 6, 1> step = jl.partialPivLu().solve(e);
        for (int c = 0; c < 6; ++c) q(7 + leftLeg_[static_cast<std::size_t>(c)]) += step(c);
      }
      qs.push_back(q);
    }
    std::vector<TruthSample> out;
    const int nj = truthKin_.jointCount();
    for (int k = 0; k <= n; ++k) {
      TruthSample s;
      s.t = k * kDt;
      s.q = qs[static_cast<std::size_t>(k + 1)];
      s.qd = (qs[static_cast<std::size_t>(k + 2)] - qs[static_cast<std::size_t>(k)]).tail(nj) /
             (2.0 * kDt);
      s.velocity = m.velocity(s.t);
      s.omega = m.angularVelocity(s.t);
      s.acceleration = m.acceleration(s.t);
      out.push_back(s);
    }
    return out;
  }

  // Sensor readings of a truth sample.
  void sense(const TruthSample& s, const SyntheticNoise& n, std::mt19937& rng, ImuReading& imu,
             Eigen::VectorXd& angles, Eigen::VectorXd& rates) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const auto noise3 = [&](double sigma) {
      const double x = unit(rng), y = unit(rng), z = unit(rng);
      return Vec3(sigma * x, sigma * y, sigma * z);
    };
    const Eigen::Matrix3d r = baseRotation(s.q);
    imu.angularVelocity = s.omega + n.gyroBias + noise3(n.gyroSigma);
    imu.specificForce =
        r.transpose() * (s.acceleration - kGravityVector) + n.accelBias + noise3(n.accelSigma);
    const int nj = truthKin_.jointCount();
    angles.resize(nj);
    rates.resize(nj);
    for (int i = 0; i < nj; ++i) {
      angles(i) = s.q(7 + i) + n.encoderSigma * unit(rng);
      rates(i) = s.qd(i) + n.rateSigma * unit(rng);
    }
  }

  // Largest errors of an estimator run over a truth sequence (after `settle` seconds).
  struct Errors {
    double position = 0.0, velocity = 0.0, tilt = 0.0, yaw = 0.0, com = 0.0, comVelocity = 0.0;
    double finalTilt = 0.0, finalYaw = 0.0;
  };
  Errors run(FloatingBaseEstimator& est, const std::vector<TruthSample>& truth,
             const SyntheticNoise& noise, const std::array<bool, 2>& contact, double settle,
             unsigned seed = 5) {
    std::mt19937 rng(seed);
    ImuReading imu;
    Eigen::VectorXd angles, rates;
    Eigen::MatrixXd jc(3, truthKin_.nv());
    Eigen::VectorXd v(truthKin_.nv());
    Errors e;
    for (std::size_t k = 1; k < truth.size(); ++k) {
      const TruthSample& s = truth[k];
      sense(s, noise, rng, imu, angles, rates);
      est.update(s.t, imu, angles, rates, contact);
      const Eigen::Matrix3d r = baseRotation(s.q);
      e.finalTilt = tiltError(est.orientation(), r);
      e.finalYaw = yawError(est.orientation(), r);
      if (s.t < settle) continue;
      truthKin_.setConfiguration(s.q);
      truthKin_.comJacobian(jc);
      v << s.velocity, s.omega, s.qd;
      const RobotStateEstimate& x = est.state();
      e.position = std::max(e.position, (x.q.head<3>() - s.q.head<3>()).norm());
      e.velocity = std::max(e.velocity, (x.v.head<3>() - s.velocity).norm());
      e.tilt = std::max(e.tilt, e.finalTilt);
      e.yaw = std::max(e.yaw, std::abs(e.finalYaw));
      e.com = std::max(e.com, (x.com - truthKin_.com()).norm());
      e.comVelocity = std::max(e.comVelocity, (x.comVelocity - jc * v).norm());
    }
    return e;
  }

  // One estimator update at time k * kDt of the robot standing still in q0_: the IMU reads
  // gravity alone, the encoders q0_'s joint angles at rest, the feet in contact as `contact`.
  void updateStill(FloatingBaseEstimator& est, int k,
                   const std::array<bool, 2>& contact = {true, true}) const {
    ImuReading imu;
    imu.specificForce = baseRotation(q0_).transpose() * Vec3(0, 0, kGravity);
    est.update(k * kDt, imu, q0_.tail(estKin_.jointCount()),
               Eigen::VectorXd::Zero(estKin_.jointCount()), contact);
  }

  sim::ModelPtr model_;
  sim::RobotLayout layout_;
  sim::MujocoKinematicModel truthKin_;
  sim::MujocoKinematicModel estKin_;
  Eigen::VectorXd q0_;
  std::vector<int> leftLeg_;
};

TEST_F(FloatingBaseEstimatorTest, ChecksItsInputs) {
  FloatingBaseEstimatorSettings bad;
  bad.odometryNoise = 0.0;
  EXPECT_THROW(FloatingBaseEstimator(estKin_, bad), std::invalid_argument);
  FloatingBaseEstimator est(estKin_);
  ImuReading imu;
  const Eigen::VectorXd joints = q0_.tail(estKin_.jointCount());
  EXPECT_THROW(est.update(0.002, imu, joints, joints, {true, true}), std::logic_error);
  EXPECT_THROW(est.reset(0.0, joints, {true, true}), std::invalid_argument);
  est.reset(0.0, q0_, {true, true});
  EXPECT_THROW(est.update(0.002, imu, joints.head(3), joints, {true, true}), std::invalid_argument);
}

TEST_F(FloatingBaseEstimatorTest, ResetReproducesTheInitialConfiguration) {
  FloatingBaseEstimator est(estKin_);
  est.reset(1.5, q0_, {true, true});
  RobotStateEstimate out;
  est.estimate(out);
  EXPECT_EQ(out.time, 1.5);
  EXPECT_LT((out.q - q0_).norm(), 1e-12);
  EXPECT_EQ(out.v.norm(), 0.0);
  truthKin_.setConfiguration(q0_);
  EXPECT_LT((out.com - truthKin_.com()).norm(), 1e-12);
  EXPECT_LT((est.footAnchor(Foot::Left) - Vec3(0, 0.1, 0)).norm(), 1e-4);
  EXPECT_LT((est.footAnchor(Foot::Right) - Vec3(0, -0.1, 0)).norm(), 1e-4);
  EXPECT_TRUE(est.anchored(Foot::Left));
}

TEST_F(FloatingBaseEstimatorTest, NoiseFreeStandingStaysExact) {
  // A still robot with perfect sensors: the estimate stays on q0 to rounding.
  const std::vector<TruthSample> truth =
      leftFootFixed(BaseMotion{q0_.head<3>(), baseRotation(q0_)}, 2.0);
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, true});
  const Errors e = run(est, truth, SyntheticNoise{}, {true, true}, 0.0);
  EXPECT_LT(e.position, 1e-9);
  EXPECT_LT(e.velocity, 1e-9);
  EXPECT_LT(e.tilt, 1e-9);
  EXPECT_LT(e.com, 1e-9);
}

TEST_F(FloatingBaseEstimatorTest, TracksTheBaseMovedAndTurnedOverAFixedFoot) {
  // The waist sways 3 cm forward, 4 cm sideways, 2 cm down at 0.5 Hz and rolls, pitches and yaws
  // by up to 0.1, 0.1, 0.2 rad at 0.4 Hz while the left sole stays put; realistic sensor noise
  // and biases (gyro bias 5e-4 rad/s about z).
  BaseMotion m = sway();
  m.angleAmplitude = Vec3(0.05, 0.05, 0.1);
  m.angleOmega = 0.8 * kPi;
  const std::vector<TruthSample> truth = leftFootFixed(m, 6.0);
  truthKin_.setConfiguration(truth.back().q);
  ASSERT_LT((truthKin_.framePose(Frame::LeftSole).position - Vec3(0, 0.1, 0)).norm(), 1e-4);
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, false});
  const SyntheticNoise noise = SyntheticNoise::realistic();
  const Errors e = run(est, truth, noise, {true, false}, 0.0);
  recordErrors(e);
  // Stated tolerances (docs/sensing.md): tilt within 8 mrad (the filter takes the sway's
  // 0.2 m/s^2 for gravity, the accelerometer bias tilts it by |b_xy| / g = 2.5 mrad), yaw within
  // the bias drift plus 2 mrad, base position within 6 mm, velocity within 2 cm/s, CoM within
  // 6 mm and 2 cm/s.
  EXPECT_LT(e.tilt, 0.008);
  EXPECT_LT(e.yaw, noise.gyroBias.z() * 6.0 + 0.002);
  EXPECT_LT(e.position, 0.006);
  EXPECT_LT(e.velocity, 0.02);
  EXPECT_LT(e.com, 0.006);
  EXPECT_LT(e.comVelocity, 0.02);
  // The same motion with the foot's contact flag off: the accelerometer alone drifts away.
  FloatingBaseEstimator blind(estKin_);
  blind.reset(0.0, q0_, {false, false});
  const Errors eb = run(blind, truth, noise, {false, false}, 0.0);
  EXPECT_GT(eb.position, 0.05);
}

TEST_F(FloatingBaseEstimatorTest, LegKinematicsVelocityKeepsAnOdometryJumpOutOfTheVelocity) {
  // The sway of the test above with realistic noise; at 3 s the left sole's anchor is moved by
  // 5 mm (a re-latch, as the walk loop's at each touch-down). The base velocity from the leg
  // kinematics (odometryVelocityNoise > 0) keeps the jump out of the velocity estimate, where
  // the position filter alone turns it into a velocity spike through its gain K_2.
  const std::vector<TruthSample> truth = leftFootFixed(sway(), 4.0);
  const SyntheticNoise noise = SyntheticNoise::realistic();
  const auto worstVelocityError = [&](const FloatingBaseEstimatorSettings& settings) {
    FloatingBaseEstimator est(estKin_, settings);
    est.reset(0.0, q0_, {true, false});
    std::mt19937 rng(11);
    ImuReading imu;
    Eigen::VectorXd angles, rates;
    double worst = 0.0;
    for (std::size_t k = 1; k < truth.size(); ++k) {
      const TruthSample& s = truth[k];
      sense(s, noise, rng, imu, angles, rates);
      est.update(s.t, imu, angles, rates, {true, false});
      if (k == static_cast<std::size_t>(std::lround(3.0 / kDt)))
        est.setFootAnchor(Foot::Left, est.footAnchor(Foot::Left) + Vec3(0.005, 0.0, 0.0));
      if (s.t > 0.5) worst = std::max(worst, (est.velocity() - s.velocity).norm());
    }
    return worst;
  };
  FloatingBaseEstimatorSettings with;
  FloatingBaseEstimatorSettings without;
  without.odometryVelocityNoise = 0.0;
  const double a = worstVelocityError(with), b = worstVelocityError(without);
  ::testing::Test::RecordProperty("velocity_error_with_m_s", std::to_string(a));
  ::testing::Test::RecordProperty("velocity_error_without_m_s", std::to_string(b));
  EXPECT_LT(a, 0.03);
  EXPECT_LT(a, 0.5 * b) << "with " << a << " m/s, without " << b << " m/s";
}

TEST_F(FloatingBaseEstimatorTest, OrientationConvergesFromATiltedInitialGuess) {
  // A still robot, the estimate started 0.1 rad off in roll and pitch (the feet latched at their
  // true positions). Without the start-up gain the linearised error follows
  // delta'' + k_P delta' + k_I delta = 0 from delta(0) = d0, delta'(0) = -k_P d0.
  const std::vector<TruthSample> truth =
      leftFootFixed(BaseMotion{q0_.head<3>(), baseRotation(q0_)}, 12.0);
  Eigen::VectorXd guess = q0_;
  const Eigen::Quaterniond tilted(baseRotation(q0_) * rpy(Vec3(0.1, -0.1, 0.0)));
  guess.segment<4>(3) << tilted.w(), tilted.x(), tilted.y(), tilted.z();
  const double d0 = tiltError(tilted.toRotationMatrix(), baseRotation(q0_));
  truthKin_.setConfiguration(q0_);
  const Vec3 left = truthKin_.framePose(Frame::LeftSole).position;
  const Vec3 right = truthKin_.framePose(Frame::RightSole).position;

  const FloatingBaseEstimatorSettings plain;  // no start-up gain by default
  FloatingBaseEstimator est(estKin_, plain);
  est.reset(0.0, guess, {true, true});
  est.setFootAnchor(Foot::Left, left);
  est.setFootAnchor(Foot::Right, right);
  const double kp = plain.attitudeGain, ki = plain.biasGain;
  const double disc = std::sqrt(kp * kp - 4.0 * ki);
  const double s1 = 0.5 * (-kp + disc), s2 = 0.5 * (-kp - disc);
  // delta = c1 e^{s1 t} + c2 e^{s2 t}: c1 + c2 = d0, s1 c1 + s2 c2 = -kp d0.
  const double c1 = d0 * (-kp - s2) / (s1 - s2), c2 = d0 - c1;
  std::mt19937 rng(1);
  ImuReading imu;
  Eigen::VectorXd angles, rates;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    sense(truth[k], SyntheticNoise{}, rng, imu, angles, rates);
    est.update(truth[k].t, imu, angles, rates, {true, true});
    if (k % 1000 == 0) {  // every 2 s
      const double t = truth[k].t;
      const double predicted = c1 * std::exp(s1 * t) + c2 * std::exp(s2 * t);
      const double actual = tiltError(est.orientation(), baseRotation(truth[k].q));
      // |delta|: the slow mode (c2 < 0) takes the signed error through zero.
      EXPECT_NEAR(actual, std::abs(predicted), 0.05 * std::abs(predicted) + 2e-4) << "t = " << t;
    }
  }
  const double finalTilt = tiltError(est.orientation(), baseRotation(q0_));
  EXPECT_LT(finalTilt, 0.1 * d0);
  // Leg odometry: the base ~0.75 m above the soles is off by that lever times the tilt.
  EXPECT_LT((est.position() - q0_.head<3>()).norm(), 0.8 * finalTilt + 5e-4);

  // With the start-up gain (5 rad/s for 1 s) the tilt is gone within the first second, also with
  // realistic sensor noise.
  FloatingBaseEstimatorSettings startup;
  startup.startupTime = 1.0;
  FloatingBaseEstimator fast(estKin_, startup);
  fast.reset(0.0, guess, {true, true});
  fast.setFootAnchor(Foot::Left, left);
  fast.setFootAnchor(Foot::Right, right);
  const std::vector<TruthSample> second(truth.begin(), truth.begin() + 1001);
  const Errors e = run(fast, second, SyntheticNoise::realistic(), {true, true}, 0.0);
  EXPECT_LT(e.finalTilt, 0.003);
  EXPECT_LT(d0 * std::exp(-plain.startupGain * 1.0), 0.003);  // the prediction agrees
}

TEST_F(FloatingBaseEstimatorTest, YawDriftWithAGyroBiasIsAsPredicted) {
  // A still, upright robot and a constant gyro bias b (no other error): yaw drifts by b_z t, the
  // tilt stays below |b_xy| / k_P.
  const std::vector<TruthSample> truth =
      leftFootFixed(BaseMotion{q0_.head<3>(), baseRotation(q0_)}, 10.0);
  SyntheticNoise bias;
  bias.gyroBias = Vec3(0.002, -0.001, 0.003);
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, true});
  std::mt19937 rng(1);
  ImuReading imu;
  Eigen::VectorXd angles, rates;
  const double bound = bias.gyroBias.head<2>().norm() / est.settings().attitudeGain;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    sense(truth[k], bias, rng, imu, angles, rates);
    est.update(truth[k].t, imu, angles, rates, {true, true});
    const Eigen::Matrix3d r = baseRotation(truth[k].q);
    const double t = truth[k].t;
    if (k % 500 == 0) {
      const double predicted = bias.gyroBias.z() * t;  // the estimate turns with the bias
      EXPECT_NEAR(yawError(est.orientation(), r), predicted, 0.01 * std::abs(predicted) + 1e-4)
          << "t = " << t;
    }
    EXPECT_LT(tiltError(est.orientation(), r), 1.05 * bound) << "t = " << t;
  }
  // The leg odometry of two feet is hardly moved by the yaw error (the soles are on both sides);
  // the tilt moves it by ~0.75 m times the tilt.
  EXPECT_LT((est.position() - q0_.head<3>()).norm(), 0.8 * bound + 5e-4);
}

TEST_F(FloatingBaseEstimatorTest, FreeFallIsPredictedFromTheAccelerometerAlone) {
  // Ballistic flight from rest with no contact: specific force zero, p = p0 + g t^2 / 2.
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {false, false});
  ImuReading imu;
  const Eigen::VectorXd joints = q0_.tail(estKin_.jointCount());
  const Eigen::VectorXd rates = Eigen::VectorXd::Zero(estKin_.jointCount());
  for (int k = 1; k <= 200; ++k) est.update(k * kDt, imu, joints, rates, {false, false});
  const double t = 200 * kDt;
  EXPECT_LT((est.position() - (q0_.head<3>() + 0.5 * t * t * kGravityVector)).norm(), 1e-9);
  EXPECT_LT((est.velocity() - t * kGravityVector).norm(), 1e-9);
  EXPECT_FALSE(est.anchored(Foot::Left));
}

TEST_F(FloatingBaseEstimatorTest, TouchDownLatchesTheSoleAndSetFootAnchorOverridesIt) {
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, false});
  EXPECT_FALSE(est.anchored(Foot::Right));
  updateStill(est, 1);  // right touch-down
  ASSERT_TRUE(est.anchored(Foot::Right));
  EXPECT_LT((est.footAnchor(Foot::Right) - Vec3(0, -0.1, 0)).norm(), 1e-4);
  // The right sole really is 5 mm lower (a patch height known from the map): the base follows by
  // half of it (two feet), once the filter has converged.
  const Vec3 lower = est.footAnchor(Foot::Right) - Vec3(0, 0, 0.005);
  est.setFootAnchor(Foot::Right, lower);
  for (int k = 2; k < 2000; ++k) updateStill(est, k);
  EXPECT_NEAR(est.position().z() - q0_(2), -0.0025, 2e-4);
  EXPECT_NEAR(est.odometryPosition().z() - q0_(2), -0.0025, 1e-9);
  updateStill(est, 2000, {true, false});  // right lift-off
  EXPECT_FALSE(est.anchored(Foot::Right));
}

TEST_F(FloatingBaseEstimatorTest, TranslateMovesTheWholeEstimateAndItStaysMoved) {
  // A re-localization: the estimate's world moves by d, the base, the anchors, q and the CoM
  // with it, and the filter then holds the moved estimate (the anchors agree with it).
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, true});
  RobotStateEstimate before, after;
  est.estimate(before);
  const Vec3 left = est.footAnchor(Foot::Left), right = est.footAnchor(Foot::Right);
  const Vec3 d(0.03, -0.02, 0.0);
  est.translate(d);
  est.estimate(after);
  EXPECT_LT((after.q.head<3>() - before.q.head<3>() - d).norm(), 1e-12);
  EXPECT_LT((after.q.tail(after.q.size() - 3) - before.q.tail(before.q.size() - 3)).norm(), 1e-12);
  EXPECT_LT((after.com - before.com - d).norm(), 1e-12);
  EXPECT_LT((est.footAnchor(Foot::Left) - left - d).norm(), 1e-12);
  EXPECT_LT((est.footAnchor(Foot::Right) - right - d).norm(), 1e-12);
  EXPECT_LT((est.odometryPosition() - q0_.head<3>() - d).norm(), 1e-12);
  for (int k = 1; k < 500; ++k) updateStill(est, k);
  EXPECT_LT((est.position() - q0_.head<3>() - d).norm(), 1e-9);
  EXPECT_LT(est.velocity().norm(), 1e-9);
}

TEST_F(FloatingBaseEstimatorTest, RotateYawTurnsTheWholeEstimateAboutThePivotAndItStaysTurned) {
  // A yaw re-localization: the estimate's world turns by 0.1 rad about the vertical through the
  // left sole; that sole stays, the right one, the base, its attitude and the CoM turn with it,
  // and the filter then holds the turned estimate.
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, true});
  RobotStateEstimate before, after;
  est.estimate(before);
  const Vec3 left = est.footAnchor(Foot::Left), right = est.footAnchor(Foot::Right);
  const double angle = 0.1;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d r0 = est.orientation();
  est.rotateYaw(angle, left);
  est.estimate(after);
  EXPECT_LT((est.footAnchor(Foot::Left) - left).norm(), 1e-12);
  EXPECT_LT((est.footAnchor(Foot::Right) - (left + turn * (right - left))).norm(), 1e-12);
  EXPECT_LT((est.position() - (left + turn * (q0_.head<3>() - left))).norm(), 1e-12);
  EXPECT_LT((after.q.head<3>() - est.position()).norm(), 1e-12);
  EXPECT_LT((est.orientation() - turn * r0).norm(), 1e-9);
  EXPECT_LT((baseRotation(after.q) - turn * r0).norm(), 1e-9);
  EXPECT_LT((after.com - (left + turn * (before.com - left))).norm(), 1e-12);
  // The joints stay.
  const long nj = estKin_.jointCount();
  EXPECT_LT((after.q.tail(nj) - before.q.tail(nj)).norm(), 1e-12);
  for (int k = 1; k < 500; ++k) updateStill(est, k);
  EXPECT_LT((est.position() - (left + turn * (q0_.head<3>() - left))).norm(), 1e-6);
  EXPECT_LT((est.orientation() - turn * r0).norm(), 1e-6);
  EXPECT_LT(est.velocity().norm(), 1e-6);
}

TEST_F(FloatingBaseEstimatorTest, StandingInSimulationWithNoisySensorsStaysWithinBounds) {
  // The whole chain on the simulated robot: 10 s standing under the joint servos, default sensor
  // noise, contact detection from the force/torque sensors, the estimator started from the true
  // initial configuration. Stated bounds (docs/sensing.md).
  const Scenario s =
      test::floorWithStep("flat", {Vec2(-2, -2), Vec2(2, 2)}, 0.0, 0.8, 0.0, Vec2(1.5, 0));
  sim::Simulation sim(s, sim::readTextFile(sim::defaultRobotModelPath()));
  sim::MujocoKinematicModel kin(sim.model(), sim.layout());
  sim.setState(q0_, Eigen::VectorXd::Zero(sim.nv()));
  sim::RobotSensorsOptions options;
  options.seed = 7;
  sim::RobotSensors sensors(sim, options);
  ContactDetectorSettings cs;
  cs.weight = kin.totalMass() * kGravity;
  ContactDetector contacts(cs);
  contacts.reset(true, true);
  FloatingBaseEstimator est(kin);
  est.reset(0.0, q0_, {true, true});
  const Eigen::VectorXd qCmd = q0_.tail(sim.layout().jointCount);
  const Eigen::VectorXd qdCmd = Eigen::VectorXd::Zero(sim.layout().jointCount);
  SensorReadings readings;
  sensors.read(readings);
  Errors e;
  sim::MujocoKinematicModel truthKin(sim.model(), sim.layout());
  Eigen::VectorXd q, v;
  Eigen::MatrixXd jc(3, sim.nv());
  int events = 0;
  double settling = 0.0;  // largest velocity error while the contacts settle [m/s]
  while (sim.time() < 10.0) {
    sim.stepServo(qCmd, qdCmd);
    sensors.read(readings);
    events += contacts.update(readings.time, readings.feet);
    est.update(readings, contacts.contacts());
    sim.getState(q, v);
    truthKin.setConfiguration(q);
    truthKin.comJacobian(jc);
    const RobotStateEstimate& x = est.state();
    if (sim.time() < 0.5) {  // the soles settle into the contacts: the feet are not fixed
      settling = std::max(settling, (x.v.head<3>() - v.head<3>()).norm());
      continue;
    }
    e.position = std::max(e.position, (x.q.head<3>() - q.head<3>()).norm());
    e.velocity = std::max(e.velocity, (x.v.head<3>() - v.head<3>()).norm());
    e.tilt = std::max(e.tilt, tiltError(est.orientation(), baseRotation(q)));
    e.yaw = std::max(e.yaw, std::abs(yawError(est.orientation(), baseRotation(q))));
    e.com = std::max(e.com, (x.com - truthKin.com()).norm());
    e.comVelocity = std::max(e.comVelocity, (x.comVelocity - jc * v).norm());
  }
  EXPECT_EQ(events, 0);
  EXPECT_TRUE(contacts.inContact(Foot::Left));
  EXPECT_TRUE(contacts.inContact(Foot::Right));
  // The drawn gyro bias's z component, the predicted yaw drift rate.
  const double drift = std::abs(sensors.gyroBias().z()) * 10.0;
  recordErrors(e);
  RecordProperty("max_settling_velocity_error_m_s", std::to_string(settling));
  EXPECT_LT(settling, 0.03);
  EXPECT_LT(e.position, 0.005);
  // 7 mm/s: the leg-kinematics velocity measurement brings the encoder rates' noise into v (2.6
  // mm/s without it, 5.1 with it; docs/sensing.md), in exchange for no velocity spike at an
  // odometry jump (LegKinematicsVelocityKeepsAnOdometryJumpOutOfTheVelocity).
  EXPECT_LT(e.velocity, 0.007);
  EXPECT_LT(e.tilt, 0.004);
  EXPECT_LT(e.yaw, drift + 0.003);
  EXPECT_LT(e.com, 0.005);
  EXPECT_LT(e.comVelocity, 0.02);
}

TEST_F(FloatingBaseEstimatorTest, UpdateAllocatesNothing) {
  FloatingBaseEstimator est(estKin_);
  est.reset(0.0, q0_, {true, true});
  ImuReading imu;
  imu.specificForce = Vec3(0.1, 0, kGravity);
  imu.angularVelocity = Vec3(0.01, 0.02, 0.03);
  const Eigen::VectorXd joints = q0_.tail(estKin_.jointCount());
  const Eigen::VectorXd rates = Eigen::VectorXd::Zero(estKin_.jointCount());
  RobotStateEstimate out;
  est.update(kDt, imu, joints, rates, {true, true});
  est.estimate(out);  // sizes `out`
  test::AllocationScope scope;
  for (int k = 2; k < 2000; ++k) {
    est.update(k * kDt, imu, joints, rates, {k % 200 < 100, true});
    est.estimate(out);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace wos::control
