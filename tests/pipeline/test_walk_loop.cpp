#include <gtest/gtest.h>

#include <fmt/format.h>
#include <sstream>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "walk_test_util.hpp"
#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/pipeline/walk_log.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos_test_temp.hpp"

#include "wos_test_alloc.hpp"

namespace wos::pipeline {
namespace {

std::string robot() {
  return sim::readTextFile(sim::defaultRobotModelPath());
}

TEST(WalkLoop, StepsInPlace) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.0, 0.05, [](double) { return 0.0; });
  ASSERT_EQ(plan.validate(), "");
  WalkLoop loop(s, robot(), plan);
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  EXPECT_EQ(o.stepsTaken, 4);
  EXPECT_EQ(o.qpFailures, 0);
  EXPECT_LT(o.maxComTrackingError, 0.05);
  ASSERT_EQ(o.landings.size(), 4u);
  for (std::size_t i = 0; i < o.landings.size(); ++i) {
    EXPECT_LT((o.landings[i].position - plan.footsteps[i + 2].position).norm(), 0.03) << i;
  }
  // The robot ends at rest, standing.
  EXPECT_GT(loop.simulation().baseHeight(), 0.65);
}

TEST(WalkLoop, WalksForward) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(8, 0.15, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan);
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  EXPECT_EQ(o.stepsTaken, 8);
  ASSERT_EQ(o.landings.size(), 8u);
  for (std::size_t i = 0; i < o.landings.size(); ++i) {
    EXPECT_LT((o.landings[i].position - plan.footsteps[i + 2].position).norm(), 0.07) << i;
  }
  EXPECT_GT(o.landings.back().position.x(), 0.8);
}

TEST(WalkLoop, IsDeterministic) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(3, 0.1, 0.05, [](double) { return 0.0; });
  WalkLoop a(s, robot(), plan), b(s, robot(), plan);
  for (int k = 0; k < 250; ++k) {
    a.stepMpc();
    b.stepMpc();
  }
  Eigen::VectorXd qa, va, qb, vb;
  a.simulation().getState(qa, va);
  b.simulation().getState(qb, vb);
  ASSERT_EQ(qa.size(), a.simulation().nq());
  for (Eigen::Index i = 0; i < qa.size(); ++i) EXPECT_EQ(qa(i), qb(i)) << i;
}

TEST(WalkLoop, AllocatesNothingAfterStart) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.1, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan);
  for (int k = 0; k < 20; ++k) loop.stepMpc();  // first calls may size buffers
  const std::size_t before = wos::test::allocationCount();
  for (int k = 0; k < 300; ++k) loop.stepMpc();  // 3 s: double and single supports, touch-downs
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  EXPECT_FALSE(loop.outcome().fell);
}

TEST(WalkLoop, StepAdjustmentMovesTheLandingWithThePushAndAllocatesNothing) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.1, 0.05, [](double) { return 0.0; });
  // When the first single support begins, and which foot swings.
  WalkLoop probe(s, robot(), plan);
  while (!probe.swinging()) probe.stepMpc();
  const double liftOff = probe.time();
  const Foot swing = probe.schedule().swing.from.foot;
  const double side = swing == Foot::Left ? 1.0 : -1.0;
  // A push toward the swing foot's side early in that single support (0.1 s, 12 N s).
  WalkLoopOptions o;
  o.stepAdjustment = true;
  o.pushes = {Push{liftOff + 0.1, Vec3(0.0, side * 120.0, 0.0), 0.1}};
  WalkLoop loop(s, robot(), plan, o);
  WalkLoop without(s, robot(), plan, [&] {
    WalkLoopOptions w = o;
    w.stepAdjustment = false;
    return w;
  }());
  for (int k = 0; k < 20; ++k) loop.stepMpc();
  const std::size_t before = wos::test::allocationCount();
  while (loop.outcome().stepsTaken < 1 && loop.stepMpc()) {
  }
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  while (without.outcome().stepsTaken < 1 && without.stepMpc()) {
  }
  const WalkOutcome& a = loop.outcome();
  ASSERT_GE(a.landings.size(), 1u);
  EXPECT_GE(a.stepAdjustment.landingAdjustments, 1);
  EXPECT_EQ(a.stepAdjustment.adjustedSteps, 1);
  EXPECT_GT(a.stepAdjustment.maxLandingShift, 0.01);
  EXPECT_LE(a.stepAdjustment.maxLandingShift, o.stepAdjustmentSettings.maxShift + 1e-9);
  // The foot landed farther toward the push than without the adjustment.
  ASSERT_GE(without.outcome().landings.size(), 1u);
  EXPECT_EQ(without.outcome().stepAdjustment.landingAdjustments, 0);
  const double moved =
      side * (a.landings[0].position.y() - without.outcome().landings[0].position.y());
  EXPECT_GT(moved, 0.01) << "landed at " << a.landings[0].position.transpose() << ", without "
                         << without.outcome().landings[0].position.transpose();
  // The plan followed the moved landing, every step still joining its footsteps.
  EXPECT_EQ(loop.plan().validate(), "");
  EXPECT_NEAR((loop.plan().footsteps[2].position - a.landings[0].position).head<2>().norm(), 0.0,
              0.03);
}

// The on-line landing repair's hook: a landing moved by 4 cm outwards early in a single support
// is where the foot lands (the swing blends to it, IS-MPC's footstep and the plan follow), the
// plan stays consistent, nothing is allocated; too close to the touch-down, nothing moves.
TEST(WalkLoop, MoveLandingMovesTheLandingInProgressAndAllocatesNothing) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.1, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan);
  EXPECT_FALSE(loop.moveLanding(Vec2(0.0, 0.04)));  // standing: no step in progress
  while (!loop.swinging()) loop.stepMpc();
  const Foot swing = loop.schedule().swing.from.foot;
  const Vec2 delta(0.0, swing == Foot::Left ? 0.04 : -0.04);
  const Vec3 planned = loop.plan().footsteps[2].position;
  const std::size_t before = wos::test::allocationCount();
  ASSERT_TRUE(loop.moveLanding(delta));
  while (loop.outcome().stepsTaken < 1 && loop.stepMpc()) {
  }
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason;
  ASSERT_GE(o.landings.size(), 1u);
  EXPECT_EQ(o.landingRepairs, 1);
  EXPECT_NEAR(o.maxLandingRepair, 0.04, 1e-12);
  EXPECT_LT((o.landings[0].position.head<2>() - (planned.head<2>() + delta)).norm(), 0.01)
      << "landed at " << o.landings[0].position.transpose();
  EXPECT_EQ(loop.plan().validate(), "");
  EXPECT_LT((loop.plan().footsteps[2].position.head<2>() - (planned.head<2>() + delta)).norm(),
            1e-12);
  // Within kMinLandingMoveTime of the next touch-down the landing stays.
  while (!loop.swinging()) loop.stepMpc();
  while (loop.schedule().touchdownTime() - loop.gaitGenerator().time() >=
         WalkLoop::kMinLandingMoveTime)
    loop.stepMpc();
  EXPECT_FALSE(loop.moveLanding(delta));
  EXPECT_EQ(loop.outcome().landingRepairs, 1);
  loop.run();
  EXPECT_FALSE(loop.outcome().fell) << loop.outcome().fallReason;
}

TEST(WalkLoop, RelocalizationStepsRefuseNaNAndNegative) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(2, 0.1, 0.05, [](double) { return 0.0; });
  for (const double bad : {std::nan(""), -0.001, std::numeric_limits<double>::infinity()}) {
    WalkLoopOptions o;
    o.maxRelocalizationYawStep = bad;
    EXPECT_THROW(WalkLoop(s, robot(), plan, o), std::invalid_argument) << bad;
  }
  WalkLoopOptions off;
  off.maxRelocalizationYawStep = 0.0;  // the yaw fix off
  EXPECT_NO_THROW(WalkLoop(s, robot(), plan, off));
}

// The controller on its own sensors (groundTruthState false): noisy IMU, encoders and foot
// force/torque sensors, contact detection, the floating-base estimator.
WalkLoopOptions estimatedState() {
  WalkLoopOptions o;
  o.groundTruthState = false;
  return o;
}

TEST(WalkLoop, WalksForwardOnItsSensors) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(8, 0.15, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan, estimatedState());
  loop.run();
  const WalkOutcome& o = loop.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  EXPECT_EQ(o.stepsTaken, 8);
  // The estimate against the simulated robot's CoM: the leg odometry drifts only by the soles'
  // slip over 8 steps.
  double worst = 0.0, worstZ = 0.0;
  for (const WalkLogRow& r : loop.log()) {
    worst = std::max(worst, (r.com - r.comTrue).head<2>().norm());
    worstZ = std::max(worstZ, std::abs(r.com.z() - r.comTrue.z()));
  }
  // Measured 2.1 cm (1.9 cm before 2026-12-17 evening: the soles now slip ~1 mm per stance
  // while their load builds up, docs/benchmarks.md).
  EXPECT_LT(worst, 0.025);
  EXPECT_LT(worstZ, 0.01);  // measured 7.5 mm (2026-12-17), at touch-downs
  EXPECT_GT(worst, 0.0);    // it is an estimate, not the truth copied
  ASSERT_EQ(o.landings.size(), 8u);
  EXPECT_GT(o.landings.back().position.x(), 0.8);
}

TEST(WalkLoop, EstimatorWithExactSensorsMatchesTheTruthStanding) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(2, 0.0, 0.05, [](double) { return 0.0; });
  WalkLoopOptions o = estimatedState();
  o.sensors.noise = sim::SensorNoise::none();
  WalkLoop loop(s, robot(), plan, o);
  for (int k = 0; k < 50; ++k) loop.stepMpc();  // 0.5 s of double support before the first step
  // Measured: up to 5.5 mm while the CoM moves over to the first support foot (4 mm before the
  // servos' damping was integrated with the contacts, 2026-12-17; not diagnosed; docs/sensing.md,
  // "In the loop").
  for (const WalkLogRow& r : loop.log()) EXPECT_LT((r.com - r.comTrue).norm(), 0.006) << r.t;
}

TEST(WalkLoop, AllocatesNothingOnItsSensors) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.1, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan, estimatedState());
  for (int k = 0; k < 20; ++k) loop.stepMpc();
  const std::size_t before = wos::test::allocationCount();
  for (int k = 0; k < 300; ++k) loop.stepMpc();
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  EXPECT_FALSE(loop.outcome().fell);
}

TEST(WalkLoop, AllocatesNothingWithTheStabilizerOnItsSensors) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(4, 0.1, 0.05, [](double) { return 0.0; });
  WalkLoopOptions o = estimatedState();
  o.stabilizer = true;
  WalkLoop loop(s, robot(), plan, o);
  for (int k = 0; k < 20; ++k) loop.stepMpc();
  const std::size_t before = wos::test::allocationCount();
  for (int k = 0; k < 300; ++k) loop.stepMpc();
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  EXPECT_FALSE(loop.outcome().fell);
}

// A plan whose landings are `dz` above the floor they are on (the map is off by dz there).
FootstepPlan planOffTheFloor(double dz) {
  return testing::straightPlan(4, 0.12, 0.05, [dz](double x) { return x > 0.05 ? dz : 0.0; });
}

TEST(WalkLoop, LateTouchDownsAreWaitedFor) {
  // The plan's landings are 1 cm above the floor: each foot reaches its planned touch-down in
  // the air, and with the contact switch goes on down until it lands.
  Scenario s = testing::floorScenario();
  const FootstepPlan plan = planOffTheFloor(0.01);
  WalkLoopOptions o;
  o.safeApexes = false;  // the swings as planned, against the true floor
  o.contactSwitch = true;
  // The landings below are where the controller knows the soles to be: with the simulator's state
  // that is where they are (the estimator would take the plan's 1 cm for the patch height).
  o.groundTruthState = true;
  WalkLoop loop(s, robot(), plan, o);
  loop.run();
  const WalkOutcome& out = loop.outcome();
  EXPECT_FALSE(out.fell) << out.fallReason;
  EXPECT_GE(out.lateTouchdowns, 3);
  EXPECT_GT(out.maxTouchdownDelay, o.lateTouchdownGrace);
  // The feet stand on the floor, not where the plan had them.
  for (std::size_t i = 1; i < out.landings.size(); ++i) {
    EXPECT_LT(out.landings[i].position.z(), 0.004) << i;
  }
  // With the clock alone no touch-down is waited for.
  o.contactSwitch = false;
  WalkLoop clock(s, robot(), plan, o);
  clock.run();
  EXPECT_EQ(clock.outcome().lateTouchdowns, 0);
}

TEST(WalkLoop, EarlyTouchDownsEndTheStep) {
  // The plan's landings are 1 cm below the floor: each foot meets the floor before its planned
  // touch-down, and the contact switch ends its step there.
  Scenario s = testing::floorScenario();
  const FootstepPlan plan = planOffTheFloor(-0.01);
  WalkLoopOptions o;
  o.safeApexes = false;
  o.contactSwitch = true;
  o.earlyTouchdownWindow = 0.2;  // off by default
  WalkLoop loop(s, robot(), plan, o);
  loop.run();
  const WalkOutcome& out = loop.outcome();
  EXPECT_FALSE(out.fell) << out.fallReason;
  EXPECT_GE(out.earlyTouchdowns, 3);
  EXPECT_GT(out.maxTouchdownAdvance, 0.0);
  // Off (the default), none.
  o.earlyTouchdownWindow = 0.0;
  WalkLoop off(s, robot(), plan, o);
  off.run();
  EXPECT_EQ(off.outcome().earlyTouchdowns, 0);
}

TEST(WalkLoop, FallIsDetected) {
  // The same plan with the floor ending just ahead: the robot walks into a hole.
  Scenario s = testing::floorScenario();
  s.patches[0].size = Vec2(1.0, 4);
  s.patches[0].center = Vec2(0.0, 0);
  const FootstepPlan plan = testing::straightPlan(8, 0.15, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan);
  loop.run();
  EXPECT_TRUE(loop.outcome().fell);
  EXPECT_GT(loop.outcome().fallTime, 0.0);
  // A part other than the feet that touches the world is named (a geom's name, or its body's).
  const std::string& why = loop.outcome().fallReason;
  if (why.rfind("a part other than the feet", 0) == 0) {
    EXPECT_NE(why.find(" ("), std::string::npos) << why;
    EXPECT_EQ(why.find("geom -1"), std::string::npos) << why;
  }
}

TEST(WalkLoop, LogCsvHasOneRowPerMpcStep) {
  const Scenario s = testing::floorScenario();
  const FootstepPlan plan = testing::straightPlan(2, 0.0, 0.05, [](double) { return 0.0; });
  WalkLoop loop(s, robot(), plan);
  for (int k = 0; k < 50; ++k) loop.stepMpc();
  EXPECT_EQ(loop.log().size(), 50u);
  EXPECT_NEAR(loop.log()[10].t, 0.1, 1e-9);
  const std::string path = ::testing::TempDir() + "walk_log.csv";
  writeLogCsv(path, loop.log());
  const std::string text = sim::readTextFile(path);
  EXPECT_EQ(text.rfind(logCsvHeader(), 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 51);
  // Every row has as many fields as the header names (session 18 found 48 against 45).
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const long columns = fields(line);
  EXPECT_EQ(columns, 58);
  while (std::getline(lines, line)) ASSERT_EQ(fields(line), columns) << line;
}

// hrp4like.xml as another maker would name it: every joint "joint_<name>", other sites, geoms,
// base body and free joint, no speed-limit numerics (the profile gives the limits), in a subfolder
// model/ of `dir`, with a profile beside that folder. With `solesInProfile`, the model has no
// sole sites: the profile adds them (`sites:`). Returns the profile's path.
std::string renamedRobot(const std::filesystem::path& dir, const std::string& profileTail = "",
                         bool solesInProfile = false) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "model");
  std::string xml = sim::readTextFile(sim::defaultRobotModelPath());
  const auto replaceAll = [&xml](const std::string& from, const std::string& to) {
    for (std::size_t at = xml.find(from); at != std::string::npos;
         at = xml.find(from, at + to.size()))
      xml.replace(at, from.size(), to);
  };
  // Speed limits: moved from the numerics into the profile.
  std::string speeds;
  const std::string tag = "<numeric name=\"wos_speed_limit_";
  for (std::size_t at = xml.find(tag); at != std::string::npos; at = xml.find(tag, at + 1)) {
    const std::size_t nameEnd = xml.find('"', at + tag.size());
    const std::size_t dataAt = xml.find("data=\"", nameEnd) + 6;
    speeds += "    joint_" + xml.substr(at + tag.size(), nameEnd - at - tag.size()) + ": " +
              xml.substr(dataAt, xml.find('"', dataAt) - dataAt) + "\n";
  }
  const std::size_t custom = xml.find("  <custom>");  // (the header comment names <custom> too)
  xml.erase(custom, xml.find("</custom>") + 9 - custom);
  const sim::Simulation bundled(testing::floorScenario(), robot());
  for (const std::string& j : bundled.layout().jointNames)
    replaceAll("\"" + j + "\"", "\"joint_" + j + "\"");
  replaceAll("\"l_sole_center\"", "\"left_sole\"");
  replaceAll("\"r_sole_center\"", "\"right_sole\"");
  replaceAll("\"l_foot\"", "\"left_foot_box\"");
  replaceAll("\"r_foot\"", "\"right_foot_box\"");
  replaceAll("\"pelvis\"", "\"waist_frame\"");
  replaceAll("\"torso\"", "\"chest_frame\"");
  replaceAll("\"head_camera\"", "\"eye\"");
  replaceAll("<body name=\"body\"", "<body name=\"base_link\"");
  replaceAll("<freejoint name=\"root\"", "<freejoint name=\"floating_base\"");
  EXPECT_EQ(xml.find("\"L_KNEE_P\""), std::string::npos);
  std::string sites;
  if (solesInProfile) {
    for (const char* site : {"<site name=\"left_sole\" pos=\"0 0.01 -0.093\"/>",
                             "<site name=\"right_sole\" pos=\"0 -0.01 -0.093\"/>"}) {
      const std::size_t at = xml.find(site);
      EXPECT_NE(at, std::string::npos) << site;
      if (at != std::string::npos) xml.erase(at, std::strlen(site));
    }
    sites =
        "sites:\n"
        "  left_sole: {body: L_ANKLE_R_LINK, pos: [0, 0.01, -0.093]}\n"
        "  right_sole: {body: R_ANKLE_R_LINK, pos: [0, -0.01, -0.093], quat: [2, 0, 0, 0]}\n";
  }
  std::ofstream(dir / "model" / "robot.xml") << xml;
  const fs::path profile = dir / "robot.yaml";
  std::ofstream(profile)
      << "model: model/robot.xml\n"
      << sites
      << "base: {body: base_link, joint: floating_base}\n"
         "feet:\n"
         "  left: {geoms: [left_foot_box], sole: left_sole}\n"
         "  right: {geoms: [right_foot_box], sole: right_sole}\n"
         "frames: {pelvis: waist_frame, torso: chest_frame, head: eye}\n"
         "camera: eye\n"
         "joints:\n"
         "  hip_yaw: [joint_L_HIP_Y, joint_R_HIP_Y]\n"
         "  hip_roll: [joint_L_HIP_R, joint_R_HIP_R]\n"
         "  hip_pitch: [joint_L_HIP_P, joint_R_HIP_P]\n"
         "  knee: [joint_L_KNEE_P, joint_R_KNEE_P]\n"
         "  ankle_pitch: [joint_L_ANKLE_P, joint_R_ANKLE_P]\n"
         "  ankle_roll: [joint_L_ANKLE_R, joint_R_ANKLE_R]\n"
         "  shoulder_roll: [joint_L_SHOULDER_R, joint_R_SHOULDER_R]\n"
         "  waist: [joint_CHEST_P, joint_CHEST_Y]\n"
         "  neck_yaw: joint_NECK_Y\n"
         "  neck_pitch: joint_NECK_P\n"
         "nominal_posture: {joint_L_HIP_P: -0.4, joint_R_HIP_P: -0.4, joint_L_KNEE_P: 0.8,\n"
         "  joint_R_KNEE_P: 0.8, joint_L_ANKLE_P: -0.4, joint_R_ANKLE_P: -0.4,\n"
         "  joint_L_ELBOW_P: -0.5, joint_R_ELBOW_P: -0.5, joint_L_SHOULDER_R: -0.08,\n"
         "  joint_R_SHOULDER_R: 0.08}\n"
         "limits:\n"
         "  torque: ctrlrange\n"
         "  speed: profile\n"
         "  speed_values:\n"
      << speeds << profileTail;
  return profile.string();
}

TEST(RobotProfileWalk, AModelNamedAnotherWayWalksThroughItsProfileAsTheBundledOne) {
  const std::filesystem::path dir = test::tempDir("wos_test_robot_profile_walk") / "renamed";
  const std::string profile = renamedRobot(dir);
  // Read from another working directory: the model's path is the profile's folder's.
  const sim::Robot renamed = test::fromAnotherDirectory([&] { return sim::readRobot(profile); });
  const Scenario s = testing::floorScenario();
  const sim::Simulation a(s, renamed), b(s, robot());
  EXPECT_EQ(a.torqueLimits(), b.torqueLimits());
  EXPECT_EQ(a.speedLimits(), b.speedLimits());
  EXPECT_EQ(a.servoGains().kp, b.servoGains().kp);
  EXPECT_EQ(a.servoGains().kd, b.servoGains().kd);
  for (int side = 0; side < 2; ++side) {
    EXPECT_EQ(a.layout().sole[side].length, 0.25);
    EXPECT_EQ(a.layout().sole[side].width, 0.13);
  }
  // The same walk, to the last bit: every name came from the profile.
  const FootstepPlan plan = testing::straightPlan(4, 0.15, 0.05, [](double) { return 0.0; });
  WalkLoop walkA(s, renamed, plan), walkB(s, robot(), plan);
  walkA.run();
  walkB.run();
  EXPECT_FALSE(walkA.outcome().fell) << walkA.outcome().fallReason;
  EXPECT_EQ(walkA.outcome().stepsTaken, 4);
  Eigen::VectorXd qa, va, qb, vb;
  walkA.simulation().getState(qa, va);
  walkB.simulation().getState(qb, vb);
  ASSERT_EQ(qa.size(), qb.size());
  for (Eigen::Index i = 0; i < qa.size(); ++i) EXPECT_EQ(qa(i), qb(i)) << i;
}

TEST(RobotProfileWalk, TheProfileAddsTheSitesAModelLacks) {
  const std::filesystem::path dir = test::tempDir("wos_test_robot_profile_walk") / "sites";
  const sim::Robot r = sim::readRobot(renamedRobot(dir, "", true));
  const Scenario s = testing::floorScenario();
  const sim::Simulation a(s, r), b(s, robot());
  for (const control::Frame f : {control::Frame::LeftSole, control::Frame::RightSole}) {
    EXPECT_EQ(a.framePosition(f), b.framePosition(f));
    EXPECT_EQ(a.frameRotation(f), b.frameRotation(f));
  }
  EXPECT_EQ(a.layout().sole[0].length, 0.25);
  // A site on a body the model lacks, a site the model has already.
  const auto refused = [&](const std::string& from, const std::string& to,
                           const std::string& field) {
    const std::string profile = renamedRobot(dir / field, "", true);
    std::string text = sim::readTextFile(profile);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(profile) << text;
    try {
      (void)sim::readRobot(profile);
      ADD_FAILURE() << "no error for " << to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), profile) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  refused("body: L_ANKLE_R_LINK", "body: L_ANKLE_LINK", "sites.left_sole.body");
  refused("  left_sole: {", "  eye: {", "sites.eye");
}

// hrp4like scaled geometrically by `l` (Froude similarity: lengths x l, masses x l^3, inertias
// and armatures x l^5, torque limits x l^4, speed limits x l^-1/2), with a profile that states no
// gains and no body radii (both derived), written into `dir`. Returns the profile's path.
std::string scaledRobot(const std::filesystem::path& dir, double l) {
  std::filesystem::create_directories(dir);
  std::string xml = sim::readTextFile(sim::defaultRobotModelPath());
  xml.erase(0, xml.find("<mujoco"));  // (the header comment)
  // (No std::regex: GCC 12 warns about its std::function at -O1 with the sanitizers.)
  const auto scaleAttribute = [&xml](const std::string& attribute, double factor) {
    const std::string key = " " + attribute + "=\"";
    for (std::size_t at = xml.find(key); at != std::string::npos; at = xml.find(key, at + 1)) {
      const std::size_t from = at + key.size(), to = xml.find('"', from);
      std::istringstream in(xml.substr(from, to - from));
      std::string scaled;
      for (double x; in >> x;) {
        if (!scaled.empty()) scaled += ' ';
        scaled += fmt::format("{:.17g}", x * factor);
      }
      xml.replace(from, to - from, scaled);
    }
  };
  for (const char* a : {"pos", "fromto"}) scaleAttribute(a, l);
  scaleAttribute("size", l);
  scaleAttribute("mass", l * l * l);
  scaleAttribute("fullinertia", std::pow(l, 5));
  scaleAttribute("armature", std::pow(l, 5));
  scaleAttribute("ctrlrange", std::pow(l, 4));
  scaleAttribute("data", 1.0 / std::sqrt(l));  // the speed-limit numerics
  // <size njmax nconmax> are counts, not lengths.
  const std::size_t size = xml.find("<size "), sizeEnd = xml.find("/>", size) + 2;
  xml.replace(size, sizeEnd - size, "<size njmax=\"500\" nconmax=\"200\"/>");
  std::ofstream(dir / "scaled.xml") << xml;
  std::string profile = sim::readTextFile(dataDirectory() + "/robots/hrp4like.yaml");
  profile.replace(profile.find("model: hrp4like.xml"), 19, "model: scaled.xml");
  profile.erase(profile.find("\nbody:") + 1);  // no body radii, no servo gains: derived
  std::ofstream(dir / "scaled.yaml") << profile;
  return (dir / "scaled.yaml").string();
}

TEST(RobotProfileWalk, ARobotScaledFromHrp4likeWalksWithGainsAndGaitDerivedFromItsSize) {
  const double l = 0.85;
  const std::string profile =
      scaledRobot(test::tempDir("wos_test_robot_profile_walk") / "scaled", l);
  const sim::Robot robot = sim::readRobot(profile);
  const Scenario s = testing::floorScenario();
  const sim::Simulation bundled(s, sim::Robot(sim::readTextFile(sim::defaultRobotModelPath())));
  {
    const sim::Simulation scaled(s, robot);
    EXPECT_NEAR(scaled.lengthScale(), l, 1e-9);
    EXPECT_NEAR(scaled.mass(), l * l * l * bundled.mass(), 1e-9);
    // Gains x l^4 (stiffness), x l^4.5 (damping).
    EXPECT_NEAR(scaled.servoGains().kp(3), std::pow(l, 4) * bundled.servoGains().kp(3), 1e-6);
    EXPECT_NEAR(scaled.servoGains().kd(3), std::pow(l, 4.5) * bundled.servoGains().kd(3), 1e-6);
    EXPECT_NEAR(scaled.layout().sole[0].length, l * 0.25, 1e-4);
  }
  // A walk of the smaller robot: eta is sqrt(g / h) of its own CoM height.
  const FootstepPlan plan =
      testing::straightPlan(6, l * 0.15, l * 0.05, [](double) { return 0.0; });
  WalkLoop walk(s, robot, plan);
  EXPECT_NEAR(walk.gaitGenerator().params().eta, 3.6 / std::sqrt(l), 1e-12);
  walk.run();
  const WalkOutcome& o = walk.outcome();
  EXPECT_FALSE(o.fell) << o.fallReason << " at " << o.fallTime;
  EXPECT_EQ(o.stepsTaken, 6);
  EXPECT_EQ(o.qpFailures, 0);
  ASSERT_EQ(o.landings.size(), 6u);
  for (std::size_t i = 0; i < o.landings.size(); ++i)
    EXPECT_LT((o.landings[i].position - plan.footsteps[i + 2].position).norm(), 0.03) << i;
}

TEST(RobotProfileWalk, AProfileNamingWhatTheModelLacksIsNamed) {
  const std::filesystem::path dir = test::tempDir("wos_test_robot_profile_walk") / "bad";
  struct Case {
    std::string from, to, field, value;
  };
  const Case cases[] = {
      {"knee: [joint_L_KNEE_P, joint_R_KNEE_P]", "knee: [joint_L_KNEE_P, R_KNEE]", "joints.knee[1]",
       "'R_KNEE'"},
      {"sole: left_sole}", "sole: l_sole_center}", "feet.left.sole", "'l_sole_center'"},
      {"geoms: [right_foot_box]", "geoms: [right_foot_box, r_toe]", "feet.right.geoms[1]",
       "'r_toe'"},
      {"head: eye}", "head: head}", "frames.head", "'head'"},
      {"joint_L_ELBOW_P: -0.5", "L_ELBOW_P: -0.5", "nominal_posture.L_ELBOW_P", "'L_ELBOW_P'"},
      {"base: {body: base_link,", "base: {body: body,", "base.body", "'body'"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::filesystem::path caseDir = dir / std::to_string(k++);
    const std::string profile = renamedRobot(caseDir);
    std::string text = sim::readTextFile(profile);
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    std::ofstream(profile) << text;
    try {
      (void)sim::readRobot(profile);
      ADD_FAILURE() << "no error for " << c.to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), profile) << e.what();
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_EQ(e.value(), c.value) << e.what();
      EXPECT_NE(std::string(e.what()).find("robot.xml"), std::string::npos) << e.what();
    }
  }
  // A speed limit for a joint the model does not have.
  const std::string profile = renamedRobot(dir / "speed", "    NOPE: 3.0\n");
  try {
    (void)sim::readRobot(profile);
    ADD_FAILURE() << "no error for a speed limit of a missing joint";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "limits.speed_values.NOPE") << e.what();
  }
}

TEST(Walk, TouchdownInGoal) {
  GoalRegion g{Vec2(1, 0), 0.5};
  Footstep f;
  f.position = Vec3(1.3, 0.3, 0);
  EXPECT_TRUE(touchdownInGoal({f}, g));
  f.position = Vec3(1.5, 0.3, 0);
  EXPECT_FALSE(touchdownInGoal({f}, g));
  // The plan's goal footstep 0.5 mm inside the edge, its landing 1 mm beside it and outside: the
  // plan was executed to the goal; a landing 2 cm off is not.
  FootstepPlan plan;
  plan.footsteps.resize(3);
  plan.footsteps[2].position = Vec3(1.4995, 0.0, 0.0);
  Footstep landed;
  landed.position = Vec3(1.5005, 0.0, 0.0);
  EXPECT_FALSE(touchdownInGoal({landed}, g));
  EXPECT_TRUE(touchdownInGoal({landed}, g, plan, kGoalLandingTolerance));
  landed.position = Vec3(1.5195, 0.0, 0.0);
  EXPECT_FALSE(touchdownInGoal({landed}, g, plan, kGoalLandingTolerance));
}

TEST(Walk, RunWritesThePlanWalkedButNotOverItsInputPlan) {
  namespace fs = std::filesystem;
  const fs::path dir = test::tempDir("WalkRunPlan");
  const fs::path scenario = dir / "floor.yaml";
  { std::ofstream(scenario) << toYaml(testing::floorScenario()); }
  const FootstepPlan plan = testing::straightPlan(2, 0.1, 0.05, [](double) { return 0.0; });
  nlohmann::json input;
  input["footsteps"] = planning::footstepsToJson(plan);
  input["steps"] = planning::stepsToJson(plan, 5);
  input["note"] = "the user's plan";
  const auto readJson = [](const fs::path& p) {
    nlohmann::json j;
    std::ifstream(p) >> j;
    return j;
  };
  WalkRequest r;
  r.scenarioPath = scenario.string();
  r.snapshots = 0;
  r.video = false;
  // A plan read from elsewhere: the run directory gets plan.json, the plan walked.
  { std::ofstream(dir / "input.json") << input.dump(); }
  r.planPath = (dir / "input.json").string();
  r.runDirectory = (dir / "elsewhere").string();
  fs::remove(dir / "elsewhere" / "plan.json");
  runWalk(r);
  const FootstepPlan back =
      planning::planFromJson(readJson(dir / "elsewhere" / "plan.json"), "plan.json");
  EXPECT_EQ(back.footsteps.size(), plan.footsteps.size());
  EXPECT_EQ(back.steps.size(), plan.steps.size());
  // The run directory's own plan.json as the input: left as it is.
  fs::create_directories(dir / "inplace");
  { std::ofstream(dir / "inplace" / "plan.json") << input.dump(); }
  r.planPath = (dir / "inplace" / "plan.json").string();
  r.runDirectory = (dir / "inplace").string();
  runWalk(r);
  EXPECT_EQ(readJson(dir / "inplace" / "plan.json"), input);
}

}  // namespace
}  // namespace wos::pipeline
