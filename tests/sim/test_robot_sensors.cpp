#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_test_util.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/robot_sensors.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/sim/standing.hpp"
#include "wos_test_alloc.hpp"

namespace wos::sim {
namespace {

constexpr double kDt = 0.002;

// The robot with MuJoCo's own gyro and accelerometer on the pelvis site, as the reference.
std::string robotWithImu() {
  std::string xml = testing::robotXml();
  const std::string tag = "<sensor>";
  const auto at = xml.find(tag);
  if (at == std::string::npos) throw std::runtime_error("robot model has no <sensor>");
  xml.insert(at + tag.size(),
             "\n    <gyro name=\"imu_gyro\" site=\"pelvis\"/>"
             "\n    <accelerometer name=\"imu_acc\" site=\"pelvis\"/>");
  return xml;
}

Vec3 sensorValue(const mjModel* m, const mjData* d, const char* name) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  const mjtNum* s = d->sensordata + m->sensor_adr[id];
  return {s[0], s[1], s[2]};
}

RobotSensorsOptions groundTruth() {
  RobotSensorsOptions o;
  o.noise = SensorNoise::none();
  o.encoderRateCutoff = 0.0;
  return o;
}

class RobotSensorsTest : public ::testing::Test {
 protected:
  RobotSensorsTest() : sim_(testing::flatScenario(), robotWithImu()) {
    MujocoKinematicModel kin(sim_.model(), sim_.layout());
    Stance st;
    st.swing.foot = Foot::Right;
    st.swing.position = Vec3(0, -0.1, 0);
    st.support.foot = Foot::Left;
    st.support.position = Vec3(0, 0.1, 0);
    const StandingResult r = standingConfiguration(kin, st, Vec3(0, 0, 0.757), RobotProfile{});
    EXPECT_TRUE(r.converged);
    q0_ = r.q;
    weight_ = kin.totalMass() * 9.81;
    sim_.setState(q0_, Eigen::VectorXd::Zero(sim_.model()->nv));
  }
  Eigen::VectorXd jointCommand() const { return q0_.tail(sim_.layout().jointCount); }
  Eigen::VectorXd zeroJoints() const { return Eigen::VectorXd::Zero(sim_.layout().jointCount); }
  Eigen::Matrix3d baseRotation() const {
    const mjtNum* q = sim_.data()->qpos + 3;
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  }
  // Holds the state, only the clock runs: every truth is constant (a = 0, omega = 0).
  void tick() { sim_.data()->time += kDt; }

  Simulation sim_;
  Eigen::VectorXd q0_;
  double weight_ = 0.0;
};

TEST_F(RobotSensorsTest, RejectsBadOptions) {
  RobotSensorsOptions o;
  o.noise.gyroNoiseDensity = -1.0;
  EXPECT_THROW(RobotSensors(sim_, o), std::invalid_argument);
  o = RobotSensorsOptions{};
  o.samplePeriod = 0.0;
  EXPECT_THROW(RobotSensors(sim_, o), std::invalid_argument);
  EXPECT_NO_THROW(RobotSensors(sim_, RobotSensorsOptions{}));
}

TEST_F(RobotSensorsTest, NoiseFreeReadingsAreTheSimulatorsTruthWhileStanding) {
  RobotSensors sensors(sim_, groundTruth());
  const mjModel* m = sim_.model();
  DataPtr scratch = makeData(m);  // MuJoCo's own gyro at the current state
  control::SensorReadings r;
  sensors.read(r);
  double worstAccel = 0.0, worstSettling = 0.0;
  Vec3 lastForceSum = Vec3::Zero();
  for (int k = 1; k <= 500; ++k) {  // 1 s
    sim_.stepServo(jointCommand(), zeroJoints());
    sensors.read(r);
    const mjData* d = sim_.data();
    EXPECT_EQ(r.time, d->time);
    for (int j = 0; j < sim_.layout().jointCount; ++j) {
      ASSERT_EQ(r.jointPosition(j), d->qpos[7 + j]);
      // Semi-implicit Euler: q_{k+1} = q_k + h qdot_{k+1}, so the difference is the velocity.
      ASSERT_NEAR(r.jointVelocity(j), d->qvel[6 + j], 1e-9);
    }
    mj_copyData(scratch.get(), m, d);
    mj_forward(m, scratch.get());
    EXPECT_LT((r.imu.angularVelocity - sensorValue(m, scratch.get(), "imu_gyro")).norm(), 1e-12);
    // MuJoCo's accelerometer after a step is that of the step's start with the explicit qacc;
    // ours is the velocity change over the step (the servos' damping is implicit): they agree
    // once the soles have settled into the contacts (the first 0.2 s jerk by up to 3 m/s^2 per
    // step there, and the two differ by that much).
    const double diff = (r.imu.specificForce - sensorValue(m, d, "imu_acc")).norm();
    (sim_.time() < 0.2 ? worstSettling : worstAccel) =
        std::max(sim_.time() < 0.2 ? worstSettling : worstAccel, diff);
    const ContactReport c = sim_.contacts();
    Vec3 sum = Vec3::Zero();
    for (std::size_t f = 0; f < 2; ++f) {
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> sole(
          d->site_xmat + 9 * sim_.layout().frameSite[f]);
      EXPECT_LT((sole * r.feet[f].force - c.footForce[f]).norm(), 1e-9);
      EXPECT_LT((sole * r.feet[f].moment - c.footMoment[f]).norm(), 1e-9);
      sum += sole * r.feet[f].force;
    }
    lastForceSum = sum;
  }
  RecordProperty("max_accelerometer_difference_m_s2", std::to_string(worstAccel));
  RecordProperty("max_settling_accelerometer_difference_m_s2", std::to_string(worstSettling));
  EXPECT_LT(worstAccel, 0.03);
  // Standing still: the accelerometer reads g up, the feet carry the weight flat, their CoPs
  // inside the soles.
  EXPECT_LT((r.imu.specificForce - baseRotation().transpose() * Vec3(0, 0, 9.81)).norm(), 0.02);
  EXPECT_NEAR(lastForceSum.z(), weight_, 0.02 * weight_);
  for (const control::FootWrench& w : r.feet) {
    Vec2 cop;
    ASSERT_TRUE(w.centerOfPressure(cop));
    EXPECT_LT(std::abs(cop.x()), 0.125);
    EXPECT_LT(std::abs(cop.y()), 0.065);
    EXPECT_GT(w.normalForce(), 0.3 * weight_);
  }
}

TEST_F(RobotSensorsTest, NoiseFreeReadingsAreTheSimulatorsTruthWhileFalling) {
  // Dropped from 0.3 m with the posture held by the servos (no gravity feed-forward, none is
  // needed in free fall): weightless until the soles land after ~0.25 s, then loaded.
  Eigen::VectorXd q = q0_;
  q(2) += 0.3;
  sim_.setState(q, Eigen::VectorXd::Zero(sim_.model()->nv));
  RobotSensors sensors(sim_, groundTruth());
  control::SensorReadings r;
  sensors.read(r);
  const Eigen::VectorXd noFeedforward = zeroJoints();
  double worstFlight = 0.0, worstAccel = 0.0, peakLoad = 0.0;
  for (int k = 1; k <= 400; ++k) {  // 0.8 s
    sim_.stepServo(jointCommand(), zeroJoints(), noFeedforward);
    sensors.read(r);
    const mjData* d = sim_.data();
    EXPECT_LT((r.imu.angularVelocity - Vec3(d->qvel[3], d->qvel[4], d->qvel[5])).norm(), 1e-12);
    const double load = r.feet[0].normalForce() + r.feet[1].normalForce();
    if (sim_.time() < 0.2) {
      EXPECT_EQ(d->ncon, 0);
      EXPECT_EQ(load, 0.0);
      EXPECT_EQ(r.feet[0].moment.norm(), 0.0);
      worstFlight = std::max(worstFlight, r.imu.specificForce.norm());
      worstAccel = std::max(worstAccel,
                            (r.imu.specificForce - sensorValue(sim_.model(), d, "imu_acc")).norm());
    }
    peakLoad = std::max(peakLoad, load);
  }
  RecordProperty("max_free_fall_specific_force_m_s2", std::to_string(worstFlight));
  EXPECT_LT(worstFlight, 1e-6);  // a rigid body in free fall: no specific force
  EXPECT_LT(worstAccel, 1e-6);
  EXPECT_GT(peakLoad, weight_);  // the landing's impact
}

TEST_F(RobotSensorsTest, WhiteNoiseHasTheStatedStandardDeviations) {
  RobotSensorsOptions o;
  o.noise = SensorNoise::none();
  const SensorNoise defaults;
  o.noise.gyroNoiseDensity = defaults.gyroNoiseDensity;
  o.noise.accelNoiseDensity = defaults.accelNoiseDensity;
  o.noise.forceNoise = defaults.forceNoise;
  o.noise.momentNoise = defaults.momentNoise;
  o.noise.encoderNoise = defaults.encoderNoise;
  o.noise.encoderResolution = defaults.encoderResolution;
  RobotSensors sensors(sim_, o);
  control::SensorReadings r;
  const int n = 20000;
  const int nj = sim_.layout().jointCount;
  std::array<Eigen::Vector3d, 4> sum{}, sum2{};  // gyro, accel, force, moment (left foot)
  for (auto& s : sum) s.setZero();
  for (auto& s : sum2) s.setZero();
  Eigen::VectorXd encSum = Eigen::VectorXd::Zero(nj), encSum2 = Eigen::VectorXd::Zero(nj);
  for (int k = 0; k < n; ++k) {
    tick();
    sensors.read(r);
    const control::SensorReadings& t = sensors.truth();
    const Vec3 e[4] = {r.imu.angularVelocity - t.imu.angularVelocity,
                       r.imu.specificForce - t.imu.specificForce, r.feet[0].force - t.feet[0].force,
                       r.feet[0].moment - t.feet[0].moment};
    for (std::size_t i = 0; i < 4; ++i) {
      sum[i] += e[i];
      sum2[i] += e[i].cwiseProduct(e[i]);
    }
    const Eigen::VectorXd de = r.jointPosition - t.jointPosition;
    encSum += de;
    encSum2 += de.cwiseProduct(de);
  }
  const double root = 1.0 / std::sqrt(o.samplePeriod);
  const double expected[4] = {o.noise.gyroNoiseDensity * root, o.noise.accelNoiseDensity * root,
                              o.noise.forceNoise, o.noise.momentNoise};
  for (std::size_t i = 0; i < 4; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double mean = sum[i](a) / n;
      const double sd = std::sqrt(sum2[i](a) / n - mean * mean);
      EXPECT_NEAR(sd, expected[i], 0.03 * expected[i]) << "sensor " << i << " axis " << a;
      EXPECT_LT(std::abs(mean), 5.0 * expected[i] / std::sqrt(n)) << "sensor " << i;
    }
  }
  // Encoders: noise then quantisation, sd = sqrt(sigma^2 + step^2 / 12); readings on the grid.
  const double step = o.noise.encoderResolution;
  const double encExpected = std::hypot(o.noise.encoderNoise, step / std::sqrt(12.0));
  for (int j = 0; j < nj; ++j) {
    const double mean = encSum(j) / n;
    EXPECT_NEAR(std::sqrt(encSum2(j) / n - mean * mean), encExpected, 0.05 * encExpected) << j;
    EXPECT_NEAR(r.jointPosition(j) / step, std::round(r.jointPosition(j) / step), 1e-6);
  }
}

TEST_F(RobotSensorsTest, BiasesDriftAndSpreadAsStated) {
  // Random walk: the bias's increments over one read have sd sigma_bw sqrt(dt).
  RobotSensorsOptions o;
  o.noise = SensorNoise::none();
  const SensorNoise defaults;
  o.noise.gyroBiasRandomWalk = defaults.gyroBiasRandomWalk;
  o.noise.accelBiasRandomWalk = defaults.accelBiasRandomWalk;
  RobotSensors sensors(sim_, o);
  control::SensorReadings r;
  sensors.read(r);
  const int n = 20000;
  Vec3 g2 = Vec3::Zero(), a2 = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec3 g = sensors.gyroBias(), a = sensors.accelBias();
    tick();
    sensors.read(r);
    g2 += (sensors.gyroBias() - g).cwiseAbs2();
    a2 += (sensors.accelBias() - a).cwiseAbs2();
    // With no white noise the reading is the truth plus the current bias.
    ASSERT_LT(
        (r.imu.angularVelocity - sensors.truth().imu.angularVelocity - sensors.gyroBias()).norm(),
        1e-15);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(g2(i) / n), defaults.gyroBiasRandomWalk * std::sqrt(kDt),
                0.03 * defaults.gyroBiasRandomWalk * std::sqrt(kDt));
    EXPECT_NEAR(std::sqrt(a2(i) / n), defaults.accelBiasRandomWalk * std::sqrt(kDt),
                0.03 * defaults.accelBiasRandomWalk * std::sqrt(kDt));
  }
  // Turn-on biases over 400 seeds: per-axis standard deviations as set (10 %: ~3 sigma).
  RobotSensorsOptions d;
  const int seeds = 400;
  Eigen::Vector4d s2 = Eigen::Vector4d::Zero();
  for (int s = 0; s < seeds; ++s) {
    d.seed = static_cast<std::uint64_t>(s);
    RobotSensors b(sim_, d);
    s2 +=
        Eigen::Vector4d(b.gyroBias().x() * b.gyroBias().x(), b.accelBias().y() * b.accelBias().y(),
                        b.wrenchBias(0).force.z() * b.wrenchBias(0).force.z(),
                        b.wrenchBias(1).moment.x() * b.wrenchBias(1).moment.x());
  }
  const Eigen::Vector4d expected(d.noise.gyroBias, d.noise.accelBias, d.noise.forceBias,
                                 d.noise.momentBias);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(std::sqrt(s2(i) / seeds), expected(i), 0.1 * expected(i)) << i;
}

TEST_F(RobotSensorsTest, SameSeedGivesTheSameReadings) {
  RobotSensorsOptions o;
  o.seed = 42;
  RobotSensors a(sim_, o), b(sim_, o);
  o.seed = 43;
  RobotSensors c(sim_, o);
  RobotSensorsOptions quietImu = o;  // seed 43 with the IMU noise off: encoders unchanged
  quietImu.noise.gyroNoiseDensity = quietImu.noise.accelNoiseDensity = 0.0;
  RobotSensors d(sim_, quietImu);
  control::SensorReadings ra, rb, rc, rd;
  std::vector<Vec3> first;
  bool differ = false;
  for (int k = 0; k < 200; ++k) {
    sim_.stepServo(jointCommand(), zeroJoints());
    a.read(ra);
    b.read(rb);
    c.read(rc);
    d.read(rd);
    ASSERT_EQ(ra.imu.angularVelocity, rb.imu.angularVelocity);
    ASSERT_EQ(ra.imu.specificForce, rb.imu.specificForce);
    ASSERT_EQ(ra.jointPosition, rb.jointPosition);
    ASSERT_EQ(ra.jointVelocity, rb.jointVelocity);
    ASSERT_EQ(ra.feet[0].force, rb.feet[0].force);
    ASSERT_EQ(ra.feet[1].moment, rb.feet[1].moment);
    ASSERT_EQ(rc.jointPosition, rd.jointPosition);
    ASSERT_EQ(rc.feet[0].force, rd.feet[0].force);
    differ = differ || ra.imu.angularVelocity != rc.imu.angularVelocity;
    first.push_back(ra.imu.specificForce);
  }
  EXPECT_TRUE(differ);
  // reset() restarts the streams: the same noise on the same states.
  sim_.setState(q0_, Eigen::VectorXd::Zero(sim_.model()->nv));
  sim_.data()->time = 0.0;
  b.reset();
  for (int k = 0; k < 200; ++k) {
    sim_.stepServo(jointCommand(), zeroJoints());
    b.read(rb);
    ASSERT_EQ(rb.imu.specificForce, first[static_cast<std::size_t>(k)]) << k;
  }
}

TEST_F(RobotSensorsTest, ReadAllocatesNothing) {
  RobotSensors sensors(sim_);
  control::SensorReadings r;
  sensors.read(r);  // sizes r
  test::AllocationScope scope;
  for (int k = 0; k < 500; ++k) {
    sim_.stepServo(jointCommand(), zeroJoints());
    sensors.read(r);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace wos::sim
