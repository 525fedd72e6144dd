// The simulated head depth camera (wos::sim::DepthSensor), the moving obstacles of the simulated
// world (Simulation::updateMovingObstacles) and perception::applyDepthNoise.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "sim_test_util.hpp"
#include "wos/perception/depth_camera.hpp"
#include "wos/perception/heightfield_raycast.hpp"
#include "wos/sim/depth_sensor.hpp"
#include "wos/sim/scene.hpp"
#include "wos/sim/simulation.hpp"
#include "wos_test_alloc.hpp"

namespace wos::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Puts the robot (straight legs, as in the model file) with its base at (x, y, 0.8 + z0) facing
// `yaw` [rad], chest and neck pitched down by the given angles [rad]; other joints at 0.
void placeRobot(Simulation& sim, double x, double y, double yaw, double chestPitch,
                double neckPitch, double z0 = 0.0, double shoulderPitch = 0.0) {
  const mjModel* m = sim.model();
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m->nv);
  q(0) = x;
  q(1) = y;
  q(2) = 0.8 + z0;
  q(3) = std::cos(0.5 * yaw);
  q(4) = 0.0;
  q(5) = 0.0;
  q(6) = std::sin(0.5 * yaw);
  const auto& names = sim.layout().jointNames;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (names[j] == "CHEST_P") q(7 + static_cast<int>(j)) = chestPitch;
    if (names[j] == "NECK_P") q(7 + static_cast<int>(j)) = neckPitch;
    if (names[j] == "R_SHOULDER_P" || names[j] == "L_SHOULDER_P")
      q(7 + static_cast<int>(j)) = shoulderPitch;
  }
  sim.setState(q, v);
}

perception::CameraIntrinsics intrinsicsOf(const DepthSensor& s) {
  perception::CameraIntrinsics k;
  k.width = s.width();
  k.height = s.height();
  k.fx = s.fx();
  k.fy = s.fy();
  k.cx = s.cx();
  k.cy = s.cy();
  k.minRange = s.minRange();
  k.maxRange = s.maxRange();
  return k;
}

perception::CameraPose poseOf(const DepthSensor& s, const Simulation& sim) {
  perception::CameraPose p;
  s.opticalPose(sim, p.rotation, p.translation);
  return p;
}

perception::DepthImage capture(const DepthSensor& s, const Simulation& sim) {
  perception::DepthImage img;
  img.width = s.width();
  img.height = s.height();
  img.depth.resize(static_cast<std::size_t>(s.width() * s.height()));
  s.capture(sim, img.depth.data());
  return img;
}

// Distance along `dir` from `o` to the axis-aligned box [lo, hi] (slab method), NaN if missed.
double rayBox(const Vec3& o, const Vec3& dir, const Vec3& lo, const Vec3& hi) {
  double tNear = -std::numeric_limits<double>::infinity();
  double tFar = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dir(k)) < 1e-15) {
      if (o(k) < lo(k) || o(k) > hi(k)) return kNaN;
      continue;
    }
    double t1 = (lo(k) - o(k)) / dir(k), t2 = (hi(k) - o(k)) / dir(k);
    if (t1 > t2) std::swap(t1, t2);
    tNear = std::max(tNear, t1);
    tFar = std::min(tFar, t2);
  }
  if (tNear > tFar || tFar < 0.0) return kNaN;
  return tNear >= 0.0 ? tNear : kNaN;
}

// Analytic depth of pixel (u, v) in a world of patches (solid boxes down to the scene's bottom)
// as they are at time t: the nearest box hit along the pixel's unit-depth ray (each box handled
// in its own yawed frame), NaN if none within range.
double analyticDepth(const Scenario& s, const perception::CameraIntrinsics& K,
                     const perception::CameraPose& pose, int u, int v, double t = 0.0) {
  const Vec3 dir = pose.rotation * K.ray(u, v);  // unit optical depth: distance = depth
  const double bottom = sceneBottom(s);
  double best = kNaN;
  for (const Patch& p : s.patchesAt(t)) {
    const Eigen::Matrix3d toLocal =
        Eigen::AngleAxisd(-p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Vec3 o = toLocal * (pose.translation - Vec3(p.center.x(), p.center.y(), 0.0));
    const Vec3 lo(-0.5 * p.size.x(), -0.5 * p.size.y(), bottom);
    const Vec3 hi(0.5 * p.size.x(), 0.5 * p.size.y(), p.height);
    const double d = rayBox(o, toLocal * dir, lo, hi);
    if (!std::isnan(d) && (std::isnan(best) || d < best)) best = d;
  }
  if (std::isnan(best) || best < K.minRange || best > K.maxRange) return kNaN;
  return best;
}

// Highest top among the patches whose section contains xy (exact, not rasterised); -inf if none.
double trueHeight(const Scenario& s, double t, const Vec2& xy) {
  double h = -std::numeric_limits<double>::infinity();
  for (const Patch& p : s.patchesAt(t))
    if (p.section().contains(xy)) h = std::max(h, p.height);
  if (s.ground) h = std::max(h, *s.ground);
  return h;
}

// Fraction of pixels where the two images agree: both without a return, or both with depths
// within `tol` [m]; `validBoth` counts the pixels with a return in both.
double agreement(const perception::DepthImage& a, const perception::DepthImage& b, double tol,
                 int* validBoth = nullptr) {
  int agree = 0, both = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    const bool va = std::isfinite(a.depth[i]), vb = std::isfinite(b.depth[i]);
    if (va && vb) ++both;
    if ((!va && !vb) || (va && vb && std::abs(a.depth[i] - b.depth[i]) < tol)) ++agree;
  }
  if (validBoth) *validBoth = both;
  return static_cast<double>(agree) / static_cast<double>(a.depth.size());
}

TEST(DepthSensor, IntrinsicsFollowTheModelCamera) {
  const Simulation sim(testing::flatScenario(), testing::robotXml());
  const DepthSensor s(sim, "head_camera", 160, 120);
  const int cam = mj_name2id(sim.model(), mjOBJ_CAMERA, "head_camera");
  ASSERT_GE(cam, 0);
  EXPECT_EQ(s.cameraId(), cam);
  EXPECT_NEAR(s.fovy(), sim.model()->cam_fovy[cam] * std::numbers::pi / 180.0, 1e-12);
  // The same pinhole as perception's model of a camera with that field of view.
  const auto K = perception::CameraIntrinsics::fromVerticalFov(160, 120, s.fovy());
  EXPECT_NEAR(s.fx(), K.fx, 1e-9);
  EXPECT_NEAR(s.fy(), K.fy, 1e-9);
  EXPECT_NEAR(s.cx(), K.cx, 1e-12);
  EXPECT_NEAR(s.cy(), K.cy, 1e-12);
  EXPECT_EQ(s.minRange(), 0.3);
  EXPECT_EQ(s.maxRange(), 4.0);
}

TEST(DepthSensor, RejectsBadConstruction) {
  const Simulation sim(testing::flatScenario(), testing::robotXml());
  EXPECT_THROW(DepthSensor(sim, "no_such_camera", 160, 120), std::runtime_error);
  EXPECT_THROW(DepthSensor(sim, "head_camera", 0, 120), std::runtime_error);
  EXPECT_THROW(DepthSensor(sim, "head_camera", 160, -1), std::runtime_error);
  EXPECT_THROW(DepthSensor(sim, "head_camera", 160, 120, 1.0, 0.5), std::runtime_error);
  EXPECT_THROW(DepthSensor(sim, "head_camera", 160, 120, kNaN, 4.0), std::runtime_error);
  EXPECT_THROW(
      DepthSensor(sim, "head_camera", 160, 120, 0.3, std::numeric_limits<double>::infinity()),
      std::runtime_error);
}

TEST(DepthSensor, OpticalFrameIsTheHeadCamerasLookingForward) {
  Simulation sim(testing::flatScenario(), testing::robotXml());
  placeRobot(sim, 0.0, 0.0, 0.5, 0.0, 0.0);
  const DepthSensor s(sim, "head_camera", 80, 60);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  s.opticalPose(sim, R, t);
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  // Upright robot with yaw 0.5, neck straight: optical z along the heading pitched down by the
  // camera's mount tilt in the head (data/robots/hrp4like.xml: atan2(0.34290, 0.93937) rad), y
  // down, x to the robot's right.
  const double a = std::atan2(0.34290, 0.93937);
  EXPECT_LT(
      (R.col(2) - Vec3(std::cos(a) * std::cos(0.5), std::cos(a) * std::sin(0.5), -std::sin(a)))
          .norm(),
      1e-5);
  EXPECT_LT(
      (R.col(1) - Vec3(-std::sin(a) * std::cos(0.5), -std::sin(a) * std::sin(0.5), -std::cos(a)))
          .norm(),
      1e-5);
  EXPECT_LT((R.col(0) - Vec3(std::sin(0.5), -std::cos(0.5), 0)).norm(), 1e-6);
  const int site = mj_name2id(sim.model(), mjOBJ_SITE, "head_camera");
  ASSERT_GE(site, 0);
  EXPECT_LT((t - Vec3(sim.data()->site_xpos[3 * site], sim.data()->site_xpos[3 * site + 1],
                      sim.data()->site_xpos[3 * site + 2]))
                .norm(),
            1e-9);
}

// Flat ground with an 8 cm step ahead: every pixel against the analytic ray-box intersection,
// the step's top, its riser (the edge) and the floor all in view.
TEST(DepthSensor, FlatGroundAndStepEdgeMatchAnalyticDepth) {
  const Scenario sc = testing::flatScenario(0.1);
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, -1.0, 0.05, 0.0, 0.3, 0.4, 0.1);
  const DepthSensor s(sim, "head_camera", 160, 120);
  const auto img = capture(s, sim);
  const auto K = intrinsicsOf(s);
  const auto pose = poseOf(s, sim);
  int floor = 0, stepTop = 0, riser = 0, none = 0;
  double worst = 0.0;
  for (int v = 0; v < s.height(); ++v)
    for (int u = 0; u < s.width(); ++u) {
      const double expected = analyticDepth(sc, K, pose, u, v);
      const float got = img.at(u, v);
      ASSERT_EQ(std::isnan(expected), std::isnan(got)) << u << "," << v << " " << expected;
      if (std::isnan(expected)) {
        ++none;
        continue;
      }
      worst = std::max(worst, std::abs(got - expected));
      const Vec3 p = pose.rotation * K.ray(u, v) * expected + pose.translation;
      if (std::abs(p.z() - 0.18) < 1e-6) {
        ++stepTop;
      } else if (std::abs(p.x() - 0.8) < 1e-6) {
        ++riser;
      } else if (std::abs(p.z() - 0.1) < 1e-6) {
        ++floor;
      }
    }
  EXPECT_LT(worst, 1e-4);  // float storage of a few metres
  EXPECT_GT(floor, 1000);
  EXPECT_GT(stepTop, 500);
  EXPECT_GT(riser, 20);
  RecordProperty("floor_step_riser_none", std::to_string(floor) + "/" + std::to_string(stepTop) +
                                              "/" + std::to_string(riser) + "/" +
                                              std::to_string(none));
}

// Looking down at its own legs and outstretched arms: rays through all geom groups hit the
// robot, the sensor's never do (it still sees the ground behind them, as analytically).
TEST(DepthSensor, NeverSeesTheRobotsOwnBody) {
  const Scenario sc = testing::flatScenario(0.0);
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, 0.0, 0.0, 0.0, 0.52, 0.43, 0.0, -1.4);
  const DepthSensor s(sim, "head_camera", 160, 120, 0.05, 4.0);
  const auto img = capture(s, sim);
  const auto K = intrinsicsOf(s);
  const auto pose = poseOf(s, sim);
  const mjModel* m = sim.model();
  int robotInView = 0;
  for (int v = 0; v < s.height(); ++v)
    for (int u = 0; u < s.width(); ++u) {
      const Vec3 dir = pose.rotation * K.ray(u, v);
      int geom = -1;
      // All geom groups, but not the head itself (the camera sits inside the head's sphere).
      mj_ray(m, sim.data(), pose.translation.data(), dir.data(), nullptr, 1,
             m->cam_bodyid[s.cameraId()], &geom);
      if (geom >= 0 && m->geom_bodyid[geom] >= sim.layout().firstRobotBody) ++robotInView;
      const double expected = analyticDepth(sc, K, pose, u, v);
      const float got = img.at(u, v);
      ASSERT_EQ(std::isnan(expected), std::isnan(got)) << u << "," << v;
      if (!std::isnan(expected)) {
        EXPECT_NEAR(got, expected, 1e-4) << u << "," << v;
      }
    }
  EXPECT_GT(robotInView, 1000) << "the pose should put the robot's body in view";
  RecordProperty("robot_pixels", robotInView);
}

// Against perception's heightfield ray caster on the Rod map, from the start pose.
TEST(DepthSensor, AgreesWithHeightfieldRaycastOnRod) {
  const Scenario sc = loadScenario(dataDirectory() + "/scenarios/rod.yaml");
  const ElevationMap map = buildElevationMap(sc);
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, -0.3, 0.0, 0.0, 0.4, 0.4);
  const DepthSensor s(sim, "head_camera", 160, 120);
  const auto img = capture(s, sim);
  perception::DepthImage ref;
  perception::renderDepth(map, intrinsicsOf(s), poseOf(s, sim), ref);
  // renderDepth has no near limit; apply the sensor's.
  for (float& d : ref.depth)
    if (d < s.minRange()) d = std::numeric_limits<float>::quiet_NaN();
  int both = 0;
  const double within1cm = agreement(img, ref, 0.01, &both);
  EXPECT_GT(both, 15000);  // most of the 19200 pixels see the floor, rod and stairs
  EXPECT_GT(within1cm, 0.95);
  RecordProperty("fraction_within_1cm", std::to_string(within1cm));
}

// The point cloud of a captured image lies on the true (exact, not rasterised) patch tops.
TEST(DepthSensor, PointCloudLandsOnTruePatchHeights) {
  const Scenario sc = loadScenario(dataDirectory() + "/scenarios/rod.yaml");
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, 0.2, 0.1, 0.1, 0.4, 0.4);
  const DepthSensor s(sim, "head_camera", 160, 120);
  const auto img = capture(s, sim);
  perception::PointCloud cloud;
  perception::depthToPointCloud(img, intrinsicsOf(s), poseOf(s, sim), {}, cloud);
  ASSERT_GT(cloud.points.size(), 15000u);
  // Each point lies on a top (at the exact height of the patch below it) or on a vertical face
  // (where the height steps within a few mm, between the lower and the higher top).
  std::size_t onTop = 0, onRiser = 0;
  double highest = -1.0;
  for (const Eigen::Vector3f& p : cloud.points) {
    const double h = trueHeight(sc, 0.0, Vec2(p.x(), p.y()));
    double hLow = h, hHigh = h;
    for (const Vec2& e : {Vec2(3e-3, 0), Vec2(-3e-3, 0), Vec2(0, 3e-3), Vec2(0, -3e-3)}) {
      const double hn = trueHeight(sc, 0.0, Vec2(p.x(), p.y()) + e);
      hLow = std::min(hLow, hn);
      hHigh = std::max(hHigh, hn);
    }
    if (std::abs(p.z() - h) < 2e-3) {
      ++onTop;
    } else if (hHigh > hLow + 2e-3 && p.z() > hLow - 2e-3 && p.z() < hHigh + 2e-3) {
      ++onRiser;
    } else {
      ADD_FAILURE() << "point off every surface: " << p.transpose() << " top below " << h;
    }
    highest = std::max(highest, static_cast<double>(p.z()));
  }
  const double fraction = static_cast<double>(onTop) / static_cast<double>(cloud.points.size());
  EXPECT_GT(fraction, 0.85);         // looking down the rod and the stairs, most pixels see tops
  EXPECT_GT(onRiser, 100u);          // and the risers of the rod and treads are in view too
  EXPECT_NEAR(highest, 0.16, 2e-3);  // tread 2 is the highest thing in view
  RecordProperty("fraction_on_top", std::to_string(fraction));
}

Scenario withMovingObstacle() {
  Scenario sc = testing::flatScenario(0.0);
  MovingObstacle o;
  o.patch.center = Vec2(1.6, 0.5);
  o.patch.size = Vec2(0.3, 0.5);
  o.patch.yaw = 0.4;
  o.patch.height = 0.6;
  o.patch.name = "a sliding crate with a long name";
  o.appearAt = 1.0;
  o.disappearAt = 5.0;
  o.path = {{2.0, Vec2(1.6, 0.5)}, {4.0, Vec2(1.6, -0.5)}};
  sc.movingObstacles.push_back(o);
  return sc;
}

double groundHitBelow(const Simulation& sim, const Vec2& xy) {
  const mjtNum from[3] = {xy.x(), xy.y(), 3.0}, down[3] = {0, 0, -1};
  const mjtByte world[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  int geom = -1;
  const double d = mj_ray(sim.model(), sim.data(), from, down, world, 1, -1, &geom);
  return geom >= 0 ? 3.0 - d : -std::numeric_limits<double>::infinity();
}

TEST(MovingObstacles, FollowTheScenarioOverTime) {
  const Scenario sc = withMovingObstacle();
  Simulation sim(sc, testing::robotXml());
  ASSERT_EQ(sim.movingObstacleCount(), 1);
  const int body = mj_name2id(sim.model(), mjOBJ_BODY, movingObstacleBodyName(0).c_str());
  ASSERT_GE(body, 0);
  ASSERT_LT(body, sim.layout().firstRobotBody);  // part of the world, not the robot
  const MovingObstacle& o = sc.movingObstacles[0];
  for (double t : {0.0, 0.99, 1.0, 1.5, 2.5, 3.0, 3.9, 4.5, 4.999, 5.0, 7.0}) {
    SCOPED_TRACE(t);
    sim.updateMovingObstacles(t);
    const Patch p = o.at(t);
    const mjtNum* x = sim.data()->xpos + 3 * body;
    // A point inside the rotated section near a corner, which the unrotated one would not hold.
    const Vec2 corner = p.center + Eigen::Rotation2Dd(p.yaw) * Vec2(0.13, 0.23);
    if (o.activeAt(t)) {
      EXPECT_NEAR(x[0], p.center.x(), 1e-12);
      EXPECT_NEAR(x[1], p.center.y(), 1e-12);
      EXPECT_NEAR(groundHitBelow(sim, p.center), 0.6, 1e-9);
      EXPECT_NEAR(groundHitBelow(sim, corner), 0.6, 1e-9);
    } else {
      EXPECT_LT(x[2], sceneBottom(sc) - 50.0);
      EXPECT_NEAR(groundHitBelow(sim, p.center), 0.0, 1e-9);  // the floor beneath
    }
    EXPECT_NEAR(groundHitBelow(sim, p.center + Vec2(0.0, 0.5)),
                trueHeight(sc, t, p.center + Vec2(0, 0.5)), 1e-9);
    // MuJoCo's own kinematics put the body exactly where updateMovingObstacles did.
    std::vector<mjtNum> xpos(x, x + 3),
        xmat(sim.data()->xmat + 9 * body, sim.data()->xmat + 9 * body + 9);
    const int g = sim.model()->body_geomadr[body];
    std::vector<mjtNum> gmat(sim.data()->geom_xmat + 9 * g, sim.data()->geom_xmat + 9 * g + 9);
    mj_kinematics(sim.model(), sim.data());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[k], xpos[k], 1e-12);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(sim.data()->xmat[9 * body + k], xmat[k], 1e-12);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(sim.data()->geom_xmat[9 * g + k], gmat[k], 1e-12);
  }
}

TEST(MovingObstacles, TouchTheRobotButNotTheStaticWorld) {
  const Scenario sc = withMovingObstacle();
  Simulation sim(sc, testing::robotXml());
  sim.updateMovingObstacles(3.0);  // present, its box reaching through the floor
  mj_forward(sim.model(), sim.data());
  const int g =
      sim.model()
          ->body_geomadr[mj_name2id(sim.model(), mjOBJ_BODY, movingObstacleBodyName(0).c_str())];
  for (int i = 0; i < sim.data()->ncon; ++i) {
    EXPECT_NE(sim.data()->contact[i].geom1, g);
    EXPECT_NE(sim.data()->contact[i].geom2, g);
  }
  // A robot geom and the obstacle's can collide (the robot's contype meets its conaffinity).
  const int pelvis = mj_name2id(sim.model(), mjOBJ_GEOM, "pelvis");
  ASSERT_GE(pelvis, 0);
  EXPECT_NE(sim.model()->geom_contype[pelvis] & sim.model()->geom_conaffinity[g], 0);
}

// The depth camera sees the obstacles where buildElevationMap(s, t) puts them.
TEST(MovingObstacles, DepthAgreesWithTheElevationMapOverTime) {
  const Scenario sc = withMovingObstacle();
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, 0.0, 0.0, 0.0, 0.1, 0.3);
  const DepthSensor s(sim, "head_camera", 160, 120);
  for (double t : {0.5, 1.5, 3.0, 3.5, 6.0}) {
    SCOPED_TRACE(t);
    sim.updateMovingObstacles(t);
    const auto img = capture(s, sim);
    perception::DepthImage ref;
    perception::renderDepth(buildElevationMap(sc, t), intrinsicsOf(s), poseOf(s, sim), ref);
    for (float& d : ref.depth)
      if (d < s.minRange()) d = std::numeric_limits<float>::quiet_NaN();
    // Every pixel exactly as the true (yawed, moving) boxes of scenario.patchesAt(t) give it.
    const auto K = intrinsicsOf(s);
    const auto pose = poseOf(s, sim);
    double worst = 0.0;
    for (int v = 0; v < s.height(); ++v)
      for (int u = 0; u < s.width(); ++u) {
        const double expected = analyticDepth(sc, K, pose, u, v, t);
        const float got = img.at(u, v);
        ASSERT_EQ(std::isnan(expected), std::isnan(got)) << u << "," << v;
        if (!std::isnan(expected)) worst = std::max(worst, std::abs(got - expected));
      }
    EXPECT_LT(worst, 1e-4);
    // And as buildElevationMap(s, t) has them, up to its conservative rasterisation at the
    // borders (the 0.6 m tall obstacle's faces move by up to a cell, 2 cm).
    EXPECT_GT(agreement(img, ref, 0.01), 0.9);
    // How many pixels see something higher than the step: only the obstacle is.
    perception::PointCloud cloud;
    perception::depthToPointCloud(img, intrinsicsOf(s), poseOf(s, sim), {}, cloud);
    int high = 0;
    for (const auto& p : cloud.points) high += p.z() > 0.3 ? 1 : 0;
    if (sc.movingObstacles[0].activeAt(t)) {
      EXPECT_GT(high, 100);
    } else {
      EXPECT_EQ(high, 0);
    }
  }
}

// In the dynamic Maze the gate across the left channel shows up at 5 s exactly where the map of
// that instant has it.
TEST(MovingObstacles, MazeDynamicGateAppearsOnTime) {
  const Scenario sc = loadScenario(dataDirectory() + "/scenarios/maze_dynamic.yaml");
  Simulation sim(sc, testing::robotXml());
  ASSERT_EQ(sim.movingObstacleCount(), 2);
  placeRobot(sim, 1.4, 7.3, -std::numbers::pi / 2, 0.1, 0.3);
  const DepthSensor s(sim, "head_camera", 160, 120);
  for (double t : {4.99, 5.0, 20.0}) {
    SCOPED_TRACE(t);
    sim.updateMovingObstacles(t);
    const auto img = capture(s, sim);
    perception::DepthImage ref;
    perception::renderDepth(buildElevationMap(sc, t), intrinsicsOf(s), poseOf(s, sim), ref);
    for (float& d : ref.depth)
      if (d < s.minRange()) d = std::numeric_limits<float>::quiet_NaN();
    const double within1cm = agreement(img, ref, 0.01);
    EXPECT_GT(within1cm, 0.9);
    perception::PointCloud cloud;
    perception::depthToPointCloud(img, intrinsicsOf(s), poseOf(s, sim), {}, cloud);
    int onGate = 0;  // points on the gate's north face or top, between the channel's walls
    for (const auto& p : cloud.points)
      onGate +=
          (p.y() > 6.29 && p.y() < 6.31 && p.x() > 0.1 && p.x() < 2.58 && p.z() > 0.2) ? 1 : 0;
    if (t < 5.0) {
      EXPECT_EQ(onGate, 0);
    } else {
      EXPECT_GT(onGate, 1000);
    }
    RecordProperty("within_1cm_at_" + std::to_string(static_cast<int>(t * 100)),
                   std::to_string(within1cm));
  }
}

// The tiled, culled capture gives exactly the image of one plain mj_ray per pixel: in the
// dynamic Maze at several times and poses, at two sizes, facing a wall closer than minRange too.
TEST(DepthSensor, CullingCaptureEqualsPlainMjRay) {
  const Scenario sc = loadScenario(dataDirectory() + "/scenarios/maze_dynamic.yaml");
  Simulation sim(sc, testing::robotXml());
  struct View {
    double x, y, yaw, chest, neck, t;
    bool seesSomething;
  };
  const View views[] = {
      {0.0, 9.2, -std::numbers::pi / 2, 0.3, 0.0, 0.0, true},  // start, looking at the V wall
      {1.4, 7.0, -std::numbers::pi / 2, 0.1, 0.2, 6.0,
       true},  // the left channel's gate just appeared
      {-1.3, 6.6, -std::numbers::pi / 2, 0.3, 0.0, 3.0, true},  // right channel, the stairs ahead
      {-1.0, 2.8, -1.2, 0.4, 0.05, 40.0, true},  // the crate sliding in front of the goal
      // The outer wall 0.1 m ahead, the optical axis level (the neck cancels the camera's mount
      // tilt): every pixel's depth is 0.1 m, too close.
      {0.0, 9.9, std::numbers::pi / 2, 0.0, -std::atan2(0.34290, 0.93937), 0.0, false},
      {3.5, 5.0, 0.3, -0.4, -0.52, 0.0, false},  // looking up past the walls' tops
  };
  // The last sensor's near limit puts the V wall, seen from the start, partly closer than
  // minRange: it must still occlude what lies behind it.
  struct Config {
    int w, h;
    double minRange;
  };
  for (const Config& config : {Config{160, 120, 0.3}, Config{77, 53, 0.3}, Config{160, 120, 2.0}}) {
    const DepthSensor s(sim, "head_camera", config.w, config.h, config.minRange);
    EXPECT_EQ(s.worldGeomCount(), static_cast<int>(sc.patches.size() + 1 + 2));  // + ground, 2
    std::vector<float> fast(static_cast<std::size_t>(config.w * config.h)), ref(fast.size());
    for (const View& view : views) {
      SCOPED_TRACE(::testing::Message() << config.w << "x" << config.h << " from "
                                        << config.minRange << " m at " << view.x << "," << view.y);
      sim.updateMovingObstacles(view.t);
      placeRobot(sim, view.x, view.y, view.yaw, view.chest, view.neck);
      s.capture(sim, fast.data());
      s.captureReference(sim, ref.data());
      int mismatches = 0, valid = 0;
      for (std::size_t i = 0; i < fast.size(); ++i) {
        const bool same = (std::isnan(fast[i]) && std::isnan(ref[i])) || fast[i] == ref[i];
        mismatches += same ? 0 : 1;
        valid += std::isfinite(ref[i]) ? 1 : 0;
      }
      EXPECT_EQ(mismatches, 0);
      if (view.seesSomething) {
        EXPECT_GT(valid, 0);
      } else {
        EXPECT_EQ(valid, 0);
      }
    }
  }
}

TEST(DepthSensor, CaptureAndObstacleUpdatesAllocateNothing) {
  const Scenario sc = withMovingObstacle();
  Simulation sim(sc, testing::robotXml());
  placeRobot(sim, 0.0, 0.0, 0.0, 0.1, 0.3);
  const DepthSensor s(sim, "head_camera", 160, 120);
  std::vector<float> out(static_cast<std::size_t>(s.width() * s.height()));
  perception::DepthImage img;
  img.width = s.width();
  img.height = s.height();
  img.depth.resize(out.size());
  std::mt19937_64 rng(7);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const std::size_t before = wos::test::allocationCount();
  for (int k = 0; k < 5; ++k) {
    sim.updateMovingObstacles(0.8 * k);
    s.capture(sim, out.data());
    s.opticalPose(sim, R, t);
    s.capture(sim, img.depth.data());
    s.captureReference(sim, img.depth.data());
    perception::applyDepthNoise(img, {}, rng);
  }
  EXPECT_EQ(wos::test::allocationCount() - before, 0u);
  EXPECT_TRUE(std::any_of(out.begin(), out.end(), [](float d) { return std::isfinite(d); }));
}

// applyDepthNoise: zero-mean Gaussian with the model's axial sigma at each depth; no-return
// pixels untouched.
TEST(DepthNoise, SamplesTheAxialSigmaOfTheStructuredLightModel) {
  const perception::StructuredLightNoise noise;
  std::mt19937_64 rng(12345);
  for (double d : {0.8, 2.0, 3.5}) {
    SCOPED_TRACE(d);
    perception::DepthImage img;
    img.width = 200;
    img.height = 100;
    img.depth.assign(20000, static_cast<float>(d));
    img.depth[7] = std::numeric_limits<float>::quiet_NaN();
    img.depth[11] = 0.0f;
    perception::applyDepthNoise(img, noise, rng);
    EXPECT_TRUE(std::isnan(img.depth[7]));
    EXPECT_EQ(img.depth[11], 0.0f);
    double sum = 0.0, sq = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < img.depth.size(); ++i) {
      if (i == 7 || i == 11) continue;
      const double e = img.depth[i] - static_cast<float>(d);
      sum += e;
      sq += e * e;
      ++n;
    }
    const double mean = sum / n, sigma = std::sqrt(sq / n - mean * mean);
    const double expected = noise.axialSigma(d);
    EXPECT_LT(std::abs(mean), 5.0 * expected / std::sqrt(n));
    EXPECT_NEAR(sigma / expected, 1.0, 0.05);  // 5 % ~ 7 standard errors of sigma at n = 2e4
  }
}

}  // namespace
}  // namespace wos::sim
