#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "sim_test_util.hpp"
#include "wos/sim/mujoco_kinematic_model.hpp"
#include "wos/sim/scene.hpp"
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
  const StandingResult r = standingConfiguration(kin, stance, target, RobotProfile{});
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
  const StandingResult r = standingConfiguration(kin, stance, target, RobotProfile{});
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

TEST(Standing, RobotStandsOnATerrainMapAcrossTheSeamsOfItsBoxes) {
  // The flat world at 0.05 m with a crate ahead on the left whose column splits the floor into
  // boxes with seams at x = -0.06 and 0.06, under both soles; as a terrain map.
  Scenario box = testing::flatScenario(0.05);
  box.patches.push_back({Vec2(0.0, 1.5), Vec2(0.12, 0.12), 0.0, 0.6, "crate"});
  Scenario s = box;
  s.patches.clear();
  s.terrain = TerrainMap{"in-memory.json", std::make_shared<ElevationMap>(buildElevationMap(box))};
  int seams = 0;
  for (const TerrainBox& b : terrainBoxes(*s.terrain->map, 100)) {
    const double x0 = s.terrain->map->origin().x() + b.ix0 * s.terrain->map->resolution();
    const double y1 = s.terrain->map->origin().y() + b.iy1 * s.terrain->map->resolution();
    if (std::abs(x0) < 0.125 && y1 > 0.1) ++seams;  // a box edge across the soles
  }
  ASSERT_GE(seams, 2);

  Simulation sim(s, testing::robotXml());
  MujocoKinematicModel kin(sim.model(), sim.layout());
  const Stance stance = initialStance(s, buildElevationMap(s));
  ASSERT_NEAR(stance.support.position.z(), 0.05, 1e-6);
  const Vec3 target = stance.midpoint() + Vec3(0, 0, comHeightForEta(3.6));
  const StandingResult r = standingConfiguration(kin, stance, target, RobotProfile{});
  ASSERT_TRUE(r.converged);
  sim.setState(r.q, Eigen::VectorXd::Zero(sim.model()->nv));
  const Eigen::VectorXd qCmd = r.q.tail(sim.layout().jointCount);
  const Eigen::VectorXd qdCmd = Eigen::VectorXd::Zero(sim.layout().jointCount);
  const double base0 = sim.baseHeight();
  ContactReport last;
  double maxRiser = 0.0;
  while (sim.time() < 1.0) {
    sim.stepServo(qCmd, qdCmd);
    last = sim.contacts();
    EXPECT_FALSE(last.nonFootContact);
    maxRiser = std::max(maxRiser, last.riserForce);
  }
  // The seams are flush: no contact pushes sideways.
  EXPECT_EQ(maxRiser, 0.0);
  EXPECT_NEAR(sim.baseHeight(), base0, 0.01);
  Eigen::VectorXd q, v;
  sim.getState(q, v);
  EXPECT_LT(v.norm(), 0.01);
  const double weight = kin.totalMass() * 9.81;
  EXPECT_NEAR(last.footForce[0].z() + last.footForce[1].z(), weight, 0.02 * weight);
  EXPECT_GT(last.footForce[0].z(), 0.3 * weight);
  EXPECT_GT(last.footForce[1].z(), 0.3 * weight);
}

// The peak riser force [N] over 0.3 s of the robot standing with both toes `into` [m] past the
// riser of the 0.08 m step at x = 0.8 of `s` (the soles on the floor below it).
double riserForceAgainstTheStep(const Scenario& s, double into) {
  Simulation sim(s, testing::robotXml());
  MujocoKinematicModel kin(sim.model(), sim.layout());
  const double x = 0.8 - 0.5 * s.foot.length + into;
  const Stance stance{Footstep{Foot::Right, Vec3(x, -0.1, 0.0), 0.0},
                      Footstep{Foot::Left, Vec3(x, 0.1, 0.0), 0.0}};
  const Vec3 target = stance.midpoint() + Vec3(0, 0, comHeightForEta(3.6));
  const StandingResult r = standingConfiguration(kin, stance, target, RobotProfile{});
  EXPECT_TRUE(r.converged);
  sim.setState(r.q, Eigen::VectorXd::Zero(sim.model()->nv));
  const Eigen::VectorXd qCmd = r.q.tail(sim.layout().jointCount);
  const Eigen::VectorXd qdCmd = Eigen::VectorXd::Zero(sim.layout().jointCount);
  double peak = 0.0;
  while (sim.time() < 0.3) {
    sim.stepServo(qCmd, qdCmd);
    peak = std::max(peak, sim.contacts().riserForce);
  }
  return peak;
}

TEST(Standing, ATerrainMapsRiserTouchedByTheToesIsRiserContactAsAPatchsIs) {
  const Scenario box = testing::flatScenario(0.0);
  Scenario map = box;
  map.patches.clear();
  map.terrain =
      TerrainMap{"in-memory.json", std::make_shared<ElevationMap>(buildElevationMap(box))};
  // Clear of the riser by 5 mm: none; 3 mm into it: riser contact, on boxes of the map as on
  // the step patch.
  EXPECT_EQ(riserForceAgainstTheStep(map, -0.005), 0.0);
  const double onMap = riserForceAgainstTheStep(map, 0.003);
  const double onPatch = riserForceAgainstTheStep(box, 0.003);
  EXPECT_GT(onMap, 20.0);
  EXPECT_GT(onPatch, 20.0);
  EXPECT_NEAR(onMap, onPatch, 0.2 * onPatch);
}

// The arms of a standing robot commanded `offset` [rad] away at once; returns the peak applied
// torque over limit (all joints) and the peak arm joint speed over its limit.
std::pair<double, double> armStep(double offset, double speedDerating, long* saturations,
                                  double armatureScale = 1.0, bool heavySoles = false) {
  const Scenario s = testing::flatScenario(0.0);
  SimulationOptions o;
  o.speedDerating = speedDerating;
  o.armatureScale = armatureScale;
  o.heavySoles = heavySoles;
  Simulation sim(s, testing::robotXml(), o);
  MujocoKinematicModel kin(sim.model(), sim.layout());
  const Stance stance = initialStance(s, buildElevationMap(s));
  const StandingResult r = standingConfiguration(
      kin, stance, stance.midpoint() + Vec3(0, 0, comHeightForEta(3.6)), RobotProfile{});
  EXPECT_TRUE(r.converged);
  sim.setState(r.q, Eigen::VectorXd::Zero(sim.model()->nv));
  const int nj = sim.layout().jointCount;
  Eigen::VectorXd qCmd = r.q.tail(nj);
  const std::vector<int> arm = {kin.jointIndex("L_SHOULDER_P"), kin.jointIndex("R_SHOULDER_P"),
                                kin.jointIndex("L_ELBOW_P"), kin.jointIndex("R_ELBOW_P")};
  for (int j : arm) qCmd(j) -= offset;
  const Eigen::VectorXd qdCmd = Eigen::VectorXd::Zero(nj);
  double peakRatio = 0.0, peakSpeedRatio = 0.0;
  while (sim.time() < 0.5) {
    sim.stepServo(qCmd, qdCmd);
    for (int j = 0; j < nj; ++j) {
      peakRatio = std::max(peakRatio, std::abs(sim.motorTorques()(j)) / sim.torqueLimits()(j));
    }
    for (int j : arm) {
      peakSpeedRatio =
          std::max(peakSpeedRatio, std::abs(sim.jointSpeeds()(j)) / sim.speedLimits()(j));
    }
  }
  if (saturations != nullptr) *saturations = sim.torqueSaturations();
  return {peakRatio, peakSpeedRatio};
}

TEST(Standing, MotorsApplyAtMostTheirLimitsDampingIncluded) {
  // The arms commanded 1.2 rad away at once (shoulders forward, elbows bent): their motors
  // saturate, and the torque each motor applies over a step (servo and damping together, as
  // MuJoCo integrated it) never exceeds its limit. The speed envelope (drive torque tapering to
  // zero at the speed limit) keeps the arm joints within 30 % of their speed limits (gravity and
  // inertia carry them past), where without it they swing at more than 1.5 times them.
  const Scenario s = testing::flatScenario(0.0);
  Simulation sim(s, testing::robotXml());
  MujocoKinematicModel kin(sim.model(), sim.layout());
  EXPECT_DOUBLE_EQ(sim.speedLimits()(kin.jointIndex("L_KNEE_P")), 2.62);
  long saturations = 0;
  const auto [torqueRatio, speedRatio] = armStep(1.2, 0.1, &saturations);
  EXPECT_GT(saturations, 0);
  EXPECT_LE(torqueRatio, 1.0 + 1e-9);
  EXPECT_GT(torqueRatio, 1.0 - 1e-9);  // some motor did reach its limit
  EXPECT_GT(speedRatio, 0.8);
  EXPECT_LT(speedRatio, 1.3);
  const auto [freeTorqueRatio, freeSpeedRatio] = armStep(1.2, -1.0, nullptr);
  EXPECT_LE(freeTorqueRatio, 1.0 + 1e-9);
  EXPECT_GT(freeSpeedRatio, 1.5);
}

TEST(Standing, MotorsApplyAtMostTheirLimitsWithLightRotors) {
  // The same with 1 % of the armature and with the heavy-sole variant (no armature at all): the
  // implicit damping of the light links overshoots the limits in several joints at once, each
  // re-integration with the joints found saturated can push others over, and the step is
  // integrated again until none is (at most once per motor).
  for (const auto& [armature, heavy] : {std::pair{0.01, false}, std::pair{1.0, true}}) {
    long saturations = 0;
    const auto [torqueRatio, speedRatio] = armStep(1.2, 0.1, &saturations, armature, heavy);
    EXPECT_GT(saturations, 0) << armature;
    EXPECT_LE(torqueRatio, 1.0 + 1e-9) << armature << " " << heavy;
    (void)speedRatio;
  }
}

TEST(Standing, FeetUseTheirOwnContactParameters) {
  const Scenario s = testing::flatScenario(0.0);
  SimulationOptions o;
  o.contact.friction = 0.45;
  Simulation sim(s, testing::robotXml(), o);
  const mjModel* m = sim.model();
  for (const int g : {sim.layout().footGeoms[0].front(), sim.layout().footGeoms[1].front()}) {
    EXPECT_EQ(m->geom_priority[g], 1);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], 0.45);
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g], o.contact.solref[0]);
  }
  EXPECT_DOUBLE_EQ(sim.contactSettings().friction, 0.45);
  o.contact.friction = std::nan("");
  EXPECT_THROW(Simulation(s, testing::robotXml(), o), std::invalid_argument);
}

}  // namespace
}  // namespace wos::sim
