// The pieces of the on-line loop that need no physics: the gait generator taking over a new plan
// from rest (as at a Fig. 17 stop), and planner.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "../gait/plan_builder.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/perception/heightfield_raycast.hpp"
#include "wos/pipeline/online_walk.hpp"
#include "wos_test_temp.hpp"

namespace wos::pipeline {
namespace {

// Counts the steps whose QP was not solved to optimality.
int failures(gait::GaitGenerator& g, int steps) {
  int n = 0;
  for (int i = 0; i < steps; ++i)
    if (g.step().qpStatus != qp::QpStatus::Optimal) ++n;
  return n;
}

// A robot at rest over a stance takes a plan initialHold + initialShift later (OnlineWalk's
// restart delay): the box holds, slides to the first support foot instead of jumping, and every
// QP stays feasible; the steps begin at the requested time.
TEST(OnlineReplan, GaitTakesOverAPlanFromRest) {
  const FootstepPlan plan = gait::test::straightPlan(4, 0.15);
  FootstepPlan rest;
  rest.footsteps = {plan.footsteps[0], plan.footsteps[1]};
  gait::GaitGenerator g(rest);
  ASSERT_EQ(failures(g, 150), 0);  // 1.5 s at rest
  const double start = g.time() + g.params().initialHold + g.params().initialShift;
  g.replacePlan(plan, start);
  const gait::BoxPose support = gait::boxPoseOf(plan.footsteps[1]);
  // The box is still at the stance midpoint now and reaches the support foot at `start`.
  EXPECT_LT((g.movingBox().at(g.time()).center - support.center).norm() -
                (gait::boxPoseBetween(plan.footsteps[0], plan.footsteps[1]).center - support.center)
                    .norm(),
            1e-9);
  EXPECT_LT((g.movingBox().at(start).center - support.center).norm(), 1e-9);
  bool single = false;
  g.swingAt(start - 0.01, nullptr, &single);
  EXPECT_FALSE(single);
  g.swingAt(start + 0.01, nullptr, &single);
  EXPECT_TRUE(single);
  EXPECT_EQ(failures(g, static_cast<int>((plan.duration() + 2.0) / g.params().delta)), 0);
  // The CoM ends over the final stance.
  const Vec3 mid =
      plan.footsteps.back().position + plan.footsteps[plan.footsteps.size() - 2].position;
  EXPECT_NEAR(g.state().com.x(), 0.5 * mid.x(), 0.02);
}

// The same hand-over at a step boundary while walking (the on-line case at every t_s^{j+1}).
TEST(OnlineReplan, GaitTakesOverAtAStepBoundary) {
  const FootstepPlan first = gait::test::straightPlan(6, 0.15);
  gait::GaitGenerator g(first);
  // Step 3 begins at firstStepTime + startTime(3); replace steps 3.. by a turning plan from the
  // stance (f^3, f^4).
  const double boundary = g.firstStepTime() + first.startTime(3);
  ASSERT_EQ(failures(g, static_cast<int>(std::lround((boundary - 0.3) / g.params().delta))), 0);
  // The new plan: from (f^3, f^4), four steps turning by 0.15 rad each, then feet together.
  FootstepPlan turn;
  turn.footsteps = {first.footsteps[2], first.footsteps[3]};
  for (int j = 0; j < 5; ++j) {
    const Footstep& sup = turn.footsteps.back();
    const Footstep& swg = turn.footsteps[turn.footsteps.size() - 2];
    const double sign = swg.foot == Foot::Left ? 1.0 : -1.0;
    const double forward = j < 4 ? 0.12 : 0.0, dtheta = j < 4 ? 0.15 : 0.0;
    Footstep f = swg;
    f.theta = sup.theta + dtheta;
    const double c = std::cos(sup.theta), sn = std::sin(sup.theta);
    f.position =
        sup.position + Vec3(c * forward - sn * sign * 0.2, sn * forward + c * sign * 0.2, 0);
    SwingTrajectory phi;
    phi.from = swg;
    phi.to = f;
    phi.apexHeight = 0.06;
    turn.footsteps.push_back(f);
    turn.steps.push_back(phi);
  }
  ASSERT_EQ(turn.validate(), "");
  g.replacePlan(turn, boundary);
  EXPECT_EQ(failures(g, static_cast<int>((turn.duration() + 2.0) / g.params().delta)), 0);
  EXPECT_GT(g.movingBox().at(g.time()).yaw, 0.3);  // the new plan's turn was walked
}

// Fraction of the mapped cells of a flat floor (z = 0) off by more than 2 cm after `frames`
// noisy frames from a still camera, with the given minReplaceJump.
double floorCellsOffBy2cm(double minReplaceJump, int frames) {
  const ElevationMap floor(Bounds{Vec2(-1, -2), Vec2(5, 2)}, 0.02, 0.0f);
  const auto K = perception::CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const perception::StructuredLightNoise noise;
  perception::ElevationMapperParams params;
  params.minReplaceJump = minReplaceJump;
  perception::ElevationMapper mapper(floor.bounds(), 0.02, params);
  mapper.recenter(Vec2(2.0, 0.0));
  std::mt19937_64 rng(3);
  perception::DepthImage img;
  perception::PointCloud cloud;
  const perception::CameraPose pose = perception::lookingPose(Vec3(0, 0, 1.35), 0.0, 0.45);
  for (int f = 0; f < frames; ++f) {
    perception::renderDepth(floor, K, pose, img, &noise, &rng);
    perception::depthToPointCloud(img, K, pose, noise, cloud);
    mapper.integrate(cloud);
  }
  const ElevationMap m = mapper.snapshot();
  int n = 0, off = 0;
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const float z = m.at({ix, iy});
      if (!ElevationMap::isGround(z)) continue;
      ++n;
      off += std::abs(z) > 0.02f;
    }
  EXPECT_GT(n, 5000);
  return static_cast<double>(off) / n;
}

// OnlineOptions' mapper setting: noise outliers no longer ratchet the floor up frame after frame
// (3 s of frames at 30 Hz from a robot standing still).
TEST(OnlineReplan, MapperKeepsAFlatFloorFlatOverManyFrames) {
  const double ratchet = floorCellsOffBy2cm(0.0, 90);
  const double online = floorCellsOffBy2cm(OnlineOptions::defaultMapperParams().minReplaceJump, 90);
  std::printf("floor cells off by > 2 cm after 90 frames: %.4f always replacing, %.4f online\n",
              ratchet, online);
  EXPECT_LT(online, 0.02);
  EXPECT_LT(online, 0.5 * ratchet) << "always replacing: " << ratchet;
}

TEST(OnlineReplan, PlannerCsvHasOneRowPerInvocation) {
  std::vector<PlannerInvocation> rows(3);
  rows[0].stats.outcome = planning::PlannerStatus::Frontier;
  rows[1].stats.outcome = planning::PlannerStatus::ExactSolution;
  rows[1].step = 1;
  rows[1].stats.iterations = 1234;
  rows[1].stats.adjusted = 77;  // the last column
  rows[2].stats.outcome = planning::PlannerStatus::KeptValidPart;
  const std::string path = test::tempFile("wos_test_online_replan", "planner.csv").string();
  writePlannerCsv(path, rows);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, plannerCsvHeader());
  EXPECT_EQ(line.rfind("j,t,outcome,iterations,tree_size,reused_vertices,removed_vertices,"
                       "plan_steps,goal_or_frontier,planning_s",
                       0),
            0u);
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find(",frontier,"), std::string::npos);
  EXPECT_EQ(lines[1].rfind("1,", 0), 0u);
  EXPECT_NE(lines[1].find(",exact_solution,1234,"), std::string::npos);
  EXPECT_EQ(lines[1].substr(lines[1].size() - 3), ",77");
  EXPECT_NE(lines[2].find(",kept_valid_part,"), std::string::npos);
  EXPECT_NE(lines[2].find(",none,"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace wos::pipeline
