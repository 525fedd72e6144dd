#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "wos/control/whole_body_ik.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/standing.hpp"

namespace wos::control {
namespace {

class WholeBodyIkTest : public ::testing::Test {
 protected:
  WholeBodyIkTest()
      : model_(sim::loadModelFromXml(sim::readTextFile(sim::defaultRobotModelPath()))),
        layout_(model_.get(), RobotProfile{}),
        kin_(model_.get(), layout_) {
    Stance st;
    st.swing.foot = Foot::Right;
    st.swing.position = Vec3(0, -0.1, 0);
    st.support.foot = Foot::Left;
    st.support.position = Vec3(0, 0.1, 0);
    const sim::StandingResult r =
        sim::standingConfiguration(kin_, st, Vec3(0, 0, 0.757), RobotProfile{});
    EXPECT_TRUE(r.converged);
    q0_ = r.q;
    ref_.comPosition = Vec3(0, 0, 0.757);
    ref_.left.position = Vec3(0, 0.1, 0);
    ref_.right.position = Vec3(0, -0.1, 0);
  }
  // Runs `ik` closed-loop on `ref` from q0_ for `steps` control steps of 2 ms; returns the
  // configuration reached, also set on kin_.
  Eigen::VectorXd settle(WholeBodyIk& ik, const IkReference& ref, int steps) {
    Eigen::VectorXd q = q0_, next(q.size());
    for (int k = 0; k < steps; ++k) {
      const Eigen::VectorXd& v = ik.solve(kin_, q, q.tail(kin_.jointCount()), ref, 0.002);
      kin_.integrate(q, v, 0.002, next);
      q = next;
    }
    kin_.setConfiguration(q);
    return q;
  }
  sim::ModelPtr model_;
  sim::RobotLayout layout_;
  sim::MujocoKinematicModel kin_;
  Eigen::VectorXd q0_;
  IkReference ref_;
};

TEST_F(WholeBodyIkTest, RotationHelpers) {
  const Eigen::Matrix3d r = rotationZ(0.3);
  EXPECT_NEAR(rotationVector(r).z(), 0.3, 1e-12);
  EXPECT_NEAR(rotationVector(r).head<2>().norm(), 0.0, 1e-12);
}

TEST_F(WholeBodyIkTest, LevelOneTasksAreTrackedExactlyDespiteLevelTwo) {
  // Swing the right foot up and sideways, move the CoM: the first-order prediction J v of every
  // level-1 task equals its commanded velocity, although the posture task pulls elsewhere.
  IkSettings s;
  s.postureWeight = 1.0;  // a strong, conflicting level-2 task
  WholeBodyIk ik(kin_, Eigen::VectorXd::Zero(kin_.jointCount()), s);
  IkReference ref = ref_;
  ref.right.inContact = false;
  ref.right.position = Vec3(0.05, -0.12, 0.05);
  ref.right.velocity = Vec3(0.1, 0, 0.2);
  ref.comVelocity = Vec3(0, 0.05, 0);
  const Eigen::VectorXd& v = ik.solve(kin_, q0_, q0_.tail(kin_.jointCount()), ref, 0.002);
  kin_.setConfiguration(q0_);
  Eigen::MatrixXd j(6, kin_.nv()), jc(3, kin_.nv());
  kin_.frameJacobian(Frame::RightSole, j);
  const Vec3 swingTarget = ref.right.velocity + s.swingGain * ik.errors().rightFoot;
  EXPECT_LT((j.topRows(3) * v - swingTarget).norm(), 1e-5);
  kin_.frameJacobian(Frame::LeftSole, j);
  EXPECT_LT((j * v).norm(), 1e-5);  // support foot still (contact gain 0, no error)
  kin_.comJacobian(jc);
  EXPECT_LT((jc * v - (ref.comVelocity + s.comGain * ik.errors().com)).norm(), 1e-5);
}

TEST_F(WholeBodyIkTest, ClosedLoopConvergesToTheReference) {
  WholeBodyIk ik(kin_, sim::nominalPosture(kin_, RobotProfile{}));
  IkReference ref = ref_;
  ref.right.inContact = false;
  ref.right.position = Vec3(0.1, -0.1, 0.08);
  ref.right.yaw = 0.2;
  ref.comPosition = Vec3(0.01, 0.07, 0.74);
  settle(ik, ref, 1000);  // 2 s
  EXPECT_LT((kin_.com() - ref.comPosition).norm(), 1e-4);
  const Pose foot = kin_.framePose(Frame::RightSole);
  EXPECT_LT((foot.position - ref.right.position).norm(), 1e-4);
  EXPECT_NEAR(std::atan2(foot.rotation(1, 0), foot.rotation(0, 0)), 0.2, 1e-3);
  EXPECT_NEAR(foot.rotation(2, 2), 1.0, 1e-6);  // flat
  // The support foot has no position feedback here (contact gain 0): only the first-order
  // integration error of 1000 steps moves it.
  EXPECT_LT((kin_.framePose(Frame::LeftSole).position - ref.left.position).norm(), 5e-4);
  EXPECT_LT(ik.errors().torso.norm(), 1e-3);  // upright waist
}

// The swing sole's roll and pitch in level 2 (IkSettings::swingTiltWeight): where a flat sole is
// reachable it is still held flat; where it is not (the sole high behind the support leg, which
// with a flat sole would need the ankle pitch beyond its range: Ditch seed 3's step up), the sole
// tilts and the position and CoM tasks are still met, whereas with the tilt in level 1 they are
// not.
TEST_F(WholeBodyIkTest, SwingTiltInLevelTwoYieldsOnlyWhereTheSoleCannotBeFlat) {
  const auto run = [&](double tiltWeight, const Vec3& target, Pose* foot) {
    IkSettings s;
    s.swingTiltWeight = tiltWeight;
    WholeBodyIk ik(kin_, sim::nominalPosture(kin_, RobotProfile{}), s);
    IkReference ref = ref_;
    ref.right.inContact = false;
    ref.right.position = target;
    settle(ik, ref, 1500);  // 3 s
    *foot = kin_.framePose(Frame::RightSole);
    return (kin_.com() - ref.comPosition).norm();
  };
  Pose foot;
  // Reachable flat: the same flat sole as with the tilt in level 1.
  EXPECT_LT(run(0.01, Vec3(0.1, -0.1, 0.08), &foot), 1e-4);  // the walk's weight
  EXPECT_LT((foot.position - Vec3(0.1, -0.1, 0.08)).norm(), 1e-4);
  EXPECT_NEAR(foot.rotation(2, 2), 1.0, 1e-6);
  // High behind the support leg.
  const Vec3 high(-0.3, -0.1, 0.25);
  Pose footLevel1, footLevel2;
  const double comLevel1 = run(0.0, high, &footLevel1);
  const double comLevel2 = run(0.01, high, &footLevel2);
  // Level 1 cannot meet position, CoM and a flat sole at once: 1.7 cm of CoM error measured.
  EXPECT_GT(comLevel1 + (footLevel1.position - high).norm(), 5e-3);
  EXPECT_LT(comLevel2, 1e-4);
  EXPECT_LT((footLevel2.position - high).norm(), 1e-4);
  EXPECT_GT(std::acos(std::min(1.0, footLevel2.rotation(2, 2))), 0.05);  // 0.52 rad measured
}

TEST_F(WholeBodyIkTest, JointLimitsAreRespected) {
  // Ask for a foot far out of reach: the legs stretch, and the knee stops at its limit.
  WholeBodyIk ik(kin_, sim::nominalPosture(kin_, RobotProfile{}));
  IkReference ref = ref_;
  ref.comPosition = Vec3(0, 0, 1.2);
  Eigen::VectorXd q = q0_, next(q.size());
  const int knee = kin_.jointIndex("R_KNEE_P");
  int locks = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd& v = ik.solve(kin_, q, q.tail(kin_.jointCount()), ref, 0.002);
    locks = std::max(locks, ik.errors().lockedJoints);
    kin_.integrate(q, v, 0.002, next);
    q = next;
    for (int i = 0; i < kin_.jointCount(); ++i) {
      ASSERT_GE(q(7 + i), kin_.jointLower(i) - 1e-9) << i;
      ASSERT_LE(q(7 + i), kin_.jointUpper(i) + 1e-9) << i;
    }
  }
  EXPECT_GT(locks, 0);
  EXPECT_LT(q(7 + knee), kin_.jointLower(knee) + 0.05);
}

TEST_F(WholeBodyIkTest, JointsSlowDownBeforeTheirLimits) {
  // The same stretch: the knee's rate toward its limit is at most the damper's gain times its
  // distance to the limit (minus the margin), so it slows down smoothly instead of stopping.
  IkSettings s;
  s.jointLimitGain = 20.0;
  WholeBodyIk ik(kin_, sim::nominalPosture(kin_, RobotProfile{}), s);
  IkReference ref = ref_;
  ref.comPosition = Vec3(0, 0, 1.2);
  Eigen::VectorXd q = q0_, next(q.size());
  const int knee = kin_.jointIndex("R_KNEE_P");
  const double bound = kin_.jointLower(knee) + s.jointLimitMargin;
  double previousRate = 0.0, largestJump = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd& v = ik.solve(kin_, q, q.tail(kin_.jointCount()), ref, 0.002);
    const double rate = v(6 + knee);
    EXPECT_GE(rate, -s.jointLimitGain * (q(7 + knee) - bound) - 1e-9) << k;
    // Near the limit (the early transient far from it has the other joints' limits in it).
    if (k > 0 && q(7 + knee) - bound < 0.1)
      largestJump = std::max(largestJump, std::abs(rate - previousRate));
    previousRate = rate;
    kin_.integrate(q, v, 0.002, next);
    q = next;
  }
  EXPECT_LT(q(7 + knee), bound + 0.01);  // it does reach the bound
  // Within 0.1 rad of the bound no jump of the knee's rate from one step to the next larger than
  // 0.2 rad/s (the former lock set it from its rate to zero in one step).
  EXPECT_LT(largestJump, 0.2);
}

TEST_F(WholeBodyIkTest, JointAccelerationLimitBoundsTheRatesSteps) {
  // A step of the CoM velocity reference (0 to 0.3 m/s sideways): without the bound the joint
  // rates jump at once; with it each rate moves by at most the limit times dt per solve, and
  // reaches the unbounded solution's rates within a few steps.
  const double dt = 0.002;
  IkSettings s;
  IkReference ref = ref_;
  ref.comVelocity = Vec3(0, 0.3, 0);
  const Eigen::VectorXd joints = q0_.tail(kin_.jointCount());
  WholeBodyIk free(kin_, sim::nominalPosture(kin_, RobotProfile{}), s);
  const Eigen::VectorXd vFree = free.solve(kin_, q0_, joints, ref, dt);
  const double freeJump = vFree.tail(kin_.jointCount()).cwiseAbs().maxCoeff();
  s.jointAccelerationLimit = 100.0;
  WholeBodyIk bounded(kin_, sim::nominalPosture(kin_, RobotProfile{}), s);
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(kin_.jointCount());
  double largestStep = 0.0;
  Eigen::VectorXd v;
  for (int k = 0; k < 200; ++k) {
    v = bounded.solve(kin_, q0_, joints, ref, dt);
    largestStep =
        std::max(largestStep, (v.tail(kin_.jointCount()) - previous).cwiseAbs().maxCoeff());
    previous = v.tail(kin_.jointCount());
  }
  EXPECT_GT(freeJump, 0.5);  // the unbounded first step [rad/s]
  EXPECT_LE(largestStep, 100.0 * dt + 1e-12);
  EXPECT_LT((v.tail(kin_.jointCount()) - vFree.tail(kin_.jointCount())).cwiseAbs().maxCoeff(),
            1e-6);
  // resetRates() starts the bound from given rates; a negative limit is refused.
  bounded.resetRates(vFree.tail(kin_.jointCount()));
  const Eigen::VectorXd again = bounded.solve(kin_, q0_, joints, ref, dt);
  EXPECT_LT((again - vFree).tail(kin_.jointCount()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(bounded.resetRates(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  s.jointAccelerationLimit = -1.0;
  EXPECT_THROW(WholeBodyIk(kin_, sim::nominalPosture(kin_, RobotProfile{}), s),
               std::invalid_argument);
}

TEST_F(WholeBodyIkTest, PostureOnlyJointsTakeNoPartInTheLevelOneTasks) {
  // The CoM moved sideways: with the shoulder rolls out of level 1 they follow the posture task
  // (nominal posture: no motion from it here), with them in level 1 they help move the CoM.
  IkSettings s;
  const int lRoll = kin_.jointIndex("L_SHOULDER_R"), rRoll = kin_.jointIndex("R_SHOULDER_R");
  IkReference ref = ref_;
  ref.comVelocity = Vec3(0, 0.1, 0);
  Eigen::VectorXd nominal = q0_.tail(kin_.jointCount());
  WholeBodyIk free(kin_, nominal, s);
  const Eigen::VectorXd vFree = free.solve(kin_, q0_, q0_.tail(kin_.jointCount()), ref, 0.002);
  s.postureOnlyJoints = {lRoll, rRoll};
  WholeBodyIk held(kin_, nominal, s);
  const Eigen::VectorXd& v = held.solve(kin_, q0_, q0_.tail(kin_.jointCount()), ref, 0.002);
  EXPECT_GT(std::abs(vFree(6 + lRoll)) + std::abs(vFree(6 + rRoll)), 1e-3);
  EXPECT_LT(std::abs(v(6 + lRoll)), 1e-9);
  EXPECT_LT(std::abs(v(6 + rRoll)), 1e-9);
  // The CoM task is still met by the other joints.
  Eigen::MatrixXd jc(3, kin_.nv());
  kin_.setConfiguration(q0_);
  kin_.comJacobian(jc);
  EXPECT_LT(
      (jc.topRows(2) * v - (ref.comVelocity + s.comGain * held.errors().com).head<2>()).norm(),
      1e-5);
}

}  // namespace
}  // namespace wos::control
