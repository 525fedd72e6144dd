#include <gtest/gtest.h>

#include <algorithm>

#include "walk_test_util.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/pipeline/walk_log.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/sim/mujoco_handles.hpp"

#include "wos_test_alloc.hpp"

namespace wos::pipeline {
namespace {

std::string robot() {
  return sim::readTextFile(sim::defaultRobotPath());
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
  for (int i = 0; i < a.simulation().model()->nq; ++i) {
    EXPECT_EQ(a.simulation().data()->qpos[i], b.simulation().data()->qpos[i]) << i;
  }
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
}

TEST(Walk, TouchdownInGoal) {
  GoalRegion g{Vec2(1, 0), 0.5};
  Footstep f;
  f.position = Vec3(1.3, 0.3, 0);
  EXPECT_TRUE(touchdownInGoal({f}, g));
  f.position = Vec3(1.5, 0.3, 0);
  EXPECT_FALSE(touchdownInGoal({f}, g));
}

}  // namespace
}  // namespace wos::pipeline
