#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "wos/perception/gaze.hpp"
#include "wos/perception/heightfield_raycast.hpp"
#include "wos/perception/localization.hpp"

using namespace wos;
using namespace wos::perception;

TEST(Gaze, InteractionMatrixMatchesFiniteDifferences) {
  // Rotating the camera by w dt must move the feature by L w dt.
  const CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.2, 0.5);
  const Vec3 target(2.0, 0.9, 0.1);
  const Eigen::Vector2d s0 = *imageFeature(pose, target);
  const double x = s0.x(), y = s0.y();
  Eigen::Matrix<double, 2, 3> L;
  L << x * y, -(1 + x * x), y, 1 + y * y, -x * y, -x;
  for (int axis = 0; axis < 3; ++axis) {
    const double dt = 1e-6;
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    w[axis] = 1.0;
    CameraPose moved = pose;
    moved.rotation = pose.rotation * Eigen::AngleAxisd(dt, w).toRotationMatrix();
    const Eigen::Vector2d ds = (*imageFeature(moved, target) - s0) / dt;
    EXPECT_NEAR(ds.x(), L(0, axis), 1e-4) << axis;
    EXPECT_NEAR(ds.y(), L(1, axis), 1e-4) << axis;
  }
}

TEST(Gaze, ServoingCentresTheSubgoal) {
  CameraPose pose = lookingPose(Vec3(0, 0, 1.4), 0.0, 0.3);
  const Vec3 subgoal(1.5, -1.0, 0.0);
  const double dt = 0.01;
  const double e0 = imageFeature(pose, subgoal)->norm();
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d w = gazeAngularVelocity(pose, subgoal);
    EXPECT_LE(w.norm(), GazeParams{}.maxRate + 1e-12);
    if (w.norm() > 0)
      pose.rotation =
          pose.rotation * Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix();
  }
  const double e1 = imageFeature(pose, subgoal)->norm();
  EXPECT_GT(e0, 0.3);
  EXPECT_LT(e1, 1e-3);
  EXPECT_FALSE(imageFeature(pose, Vec3(-5, 0, 1.4)).has_value());  // behind the camera
}

TEST(Localization, GroundTruthIsExactAndDriftGrows) {
  const CameraPose truth = lookingPose(Vec3(1, 2, 1.4), 0.3, 0.5);
  GroundTruthLocalization gt;
  EXPECT_TRUE(gt.estimate(truth, 1.0).rotation.isApprox(truth.rotation));
  DriftingLocalization a({.seed = 3}), b({.seed = 3});
  double early = 0, late = 0;
  for (int k = 1; k <= 6000; ++k) {
    const double t = 0.01 * k;
    const CameraPose ea = a.estimate(truth, t), eb = b.estimate(truth, t);
    EXPECT_TRUE(ea.translation.isApprox(eb.translation));  // deterministic with a seed
    EXPECT_TRUE(ea.rotation.isUnitary(1e-9));
    if (k == 100) early = a.positionBias().norm();
    if (k == 6000) late = a.positionBias().norm();
  }
  // A random walk of 0.002 m/sqrt(s) per axis: after 60 s the bias has a spread of ~0.027 m.
  EXPECT_GT(late, early);
  EXPECT_LT(late, 0.2);
}
