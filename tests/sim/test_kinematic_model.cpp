// Every Jacobian the controller uses, checked against finite differences of the kinematics.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>

#include "sim_test_util.hpp"
#include "wos/control/whole_body_ik.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"

namespace wos::sim {
namespace {

using control::Frame;

Eigen::VectorXd randomConfiguration(const control::KinematicModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(model.nq());
  q.head<3>() = Vec3(u(rng), u(rng), 0.8 + 0.1 * u(rng));
  Eigen::Vector4d quat(u(rng), u(rng), u(rng), u(rng));
  q.segment<4>(3) = quat.normalized();
  for (int i = 0; i < model.jointCount(); ++i) {
    const double lo = model.jointLower(i), hi = model.jointUpper(i);
    q(7 + i) = lo + (hi - lo) * 0.5 * (1.0 + u(rng));
  }
  return q;
}

class KinematicModelTest : public ::testing::Test {
 protected:
  KinematicModelTest()
      : model_(loadModelFromXml(testing::robotXml())),
        layout_(model_.get(), RobotProfile{}),
        kin_(model_.get(), layout_) {}
  ModelPtr model_;
  RobotLayout layout_;
  MujocoKinematicModel kin_;
};

TEST_F(KinematicModelTest, SizesAndLimits) {
  EXPECT_EQ(kin_.nq(), 31);
  EXPECT_EQ(kin_.nv(), 30);
  EXPECT_EQ(kin_.jointCount(), 24);
  EXPECT_EQ(kin_.jointIndex("R_HIP_Y"), 0);
  EXPECT_EQ(kin_.jointIndex("NECK_P"), 15);
  EXPECT_EQ(kin_.jointIndex("nonexistent"), -1);
  EXPECT_NEAR(kin_.jointLower(kin_.jointIndex("R_KNEE_P")), 0.0122173, 1e-9);
  EXPECT_NEAR(kin_.totalMass(), 38.05, 0.01);
}

TEST_F(KinematicModelTest, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(7);
  const int nv = kin_.nv();
  const double h = 1e-6;
  Eigen::MatrixXd jc(3, nv), jf(6, nv);
  Eigen::VectorXd qPlus(kin_.nq()), dv(nv);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(kin_, rng);
    kin_.setConfiguration(q);
    const Vec3 c0 = kin_.com();
    kin_.comJacobian(jc);
    control::Pose p0[control::kFrameCount];
    Eigen::MatrixXd jframe[control::kFrameCount];
    for (int f = 0; f < control::kFrameCount; ++f) {
      p0[f] = kin_.framePose(static_cast<Frame>(f));
      jframe[f].resize(6, nv);
      kin_.frameJacobian(static_cast<Frame>(f), jframe[f]);
    }
    for (int k = 0; k < nv; ++k) {
      dv.setZero();
      dv(k) = 1.0;
      kin_.integrate(q, dv, h, qPlus);
      kin_.setConfiguration(qPlus);
      const Vec3 dc = (kin_.com() - c0) / h;
      EXPECT_LT((dc - jc.col(k)).norm(), 1e-5) << "CoM column " << k;
      for (int f = 0; f < control::kFrameCount; ++f) {
        const control::Pose p = kin_.framePose(static_cast<Frame>(f));
        const Vec3 dp = (p.position - p0[f].position) / h;
        const Vec3 dw = control::rotationVector(p.rotation * p0[f].rotation.transpose()) / h;
        EXPECT_LT((dp - jframe[f].col(k).head<3>()).norm(), 1e-5) << "frame " << f << " col " << k;
        EXPECT_LT((dw - jframe[f].col(k).tail<3>()).norm(), 1e-5) << "frame " << f << " col " << k;
      }
    }
  }
}

TEST_F(KinematicModelTest, IntegrateKeepsUnitQuaternion) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kin_.nq());
  q(3) = 1.0;
  Eigen::VectorXd v = Eigen::VectorXd::Constant(kin_.nv(), 0.7), out(kin_.nq());
  kin_.integrate(q, v, 0.3, out);
  EXPECT_NEAR(out.segment<4>(3).norm(), 1.0, 1e-12);
  EXPECT_NEAR(out(7), 0.21, 1e-12);
}

}  // namespace
}  // namespace wos::sim
