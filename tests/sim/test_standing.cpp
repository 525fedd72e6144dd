#include <gtest/gtest.h>

#include <algorithm>

#include "sim_test_util.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/sim/standing.hpp"

namespace wos::sim {
namespace {

TEST(Standing, ComHeightForEta) {
  EXPECT_NEAR(comHeightForEta(3.6), 0.757, 5e-4);
}

TEST(Standing, ConfigurationPutsFeetOnFootstepsAndComOverThem) {
  const Scenario s = testing::flatScenario(0.2);
  Simulation sim(s, testing::robotXml());
  MujocoKinematicModel kin(sim.model(), sim.layout());
  const Stance stance = initialStance(s, buildElevationMap(s));
  const Vec3 target = stance.midpoint() + Vec3(0, 0, comHeightForEta(3.6));
  const StandingResult r = standingConfiguration(kin, stance, target);
  ASSERT_TRUE(r.converged) << r.comError << " " << r.footError;
  kin.setConfiguration(r.q);
  EXPECT_LT((kin.com() - target).norm(), 1e-4);
  const control::Pose left = kin.framePose(control::Frame::LeftSole);
  EXPECT_LT((left.position - Vec3(0, 0.1, 0.2)).norm(), 1e-4);
  EXPECT_NEAR(left.rotation(2, 2), 1.0, 1e-6);  // flat
  for (int i = 0; i < kin.jointCount(); ++i) {
    EXPECT_GE(r.q(7 + i), kin.jointLower(i));
    EXPECT_LE(r.q(7 + i), kin.jointUpper(i));
  }
  EXPECT_GT(r.q(7 + kin.jointIndex("R_KNEE_P")), 0.3);  // knees bent
}

TEST(Standing, RobotStandsStillForTwoSecondsUnderJointPd) {
  const Scenario s = testing::flatScenario(0.0);
  Simulation sim(s, testing::robotXml());
  MujocoKinematicModel kin(sim.model(), sim.layout());
  const Stance stance = initialStance(s, buildElevationMap(s));
  const Vec3 target = stance.midpoint() + Vec3(0, 0, comHeightForEta(3.6));
  const StandingResult r = standingConfiguration(kin, stance, target);
  ASSERT_TRUE(r.converged);
  sim.setState(r.q, Eigen::VectorXd::Zero(sim.model()->nv));
  const Eigen::VectorXd qCmd = r.q.tail(sim.layout().jointCount);
  const Eigen::VectorXd qdCmd = Eigen::VectorXd::Zero(sim.layout().jointCount);
  const double base0 = sim.baseHeight();
  double maxRatio = 0.0;
  ContactReport last;
  while (sim.time() < 2.0) {
    sim.stepServo(qCmd, qdCmd);
    last = sim.contacts();
    EXPECT_FALSE(last.nonFootContact);
    // Flat soles on flat ground: every contact is a support contact, none a strike.
    EXPECT_EQ(last.riserForce, 0.0);
    // The first 0.1 s are the contacts' settling (soles placed exactly at the surface).
    if (sim.time() > 0.1)
      maxRatio = std::max({maxRatio, last.frictionRatio, last.footFrictionRatio});
  }
  EXPECT_NEAR(sim.baseHeight(), base0, 0.01);
  Eigen::VectorXd q, v;
  sim.getState(q, v);
  kin.setConfiguration(q);
  EXPECT_LT((kin.com() - target).head<2>().norm(), 0.01);
  EXPECT_LT(v.norm(), 0.01);
  // Both feet carry the weight, which the world frame sees as an upward force.
  const double weight = kin.totalMass() * 9.81;
  EXPECT_NEAR(last.footForce[0].z() + last.footForce[1].z(), weight, 0.02 * weight);
  EXPECT_GT(last.footForce[0].z(), 0.3 * weight);
  EXPECT_GT(last.footForce[1].z(), 0.3 * weight);
  EXPECT_LT(maxRatio, 0.05);
}

}  // namespace
}  // namespace wos::sim
