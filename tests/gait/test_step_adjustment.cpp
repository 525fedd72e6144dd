#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plan_builder.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/gait/step_adjustment.hpp"

namespace wos::gait {
namespace {

TEST(StepAdjustment, TheShiftSolvesTheStabilityConditionForTheLanding) {
  // e = e^{-eta tau} (1 - e^{-eta T_d}) Delta.
  const double eta = 3.6, tau = 0.3, dwell = 1.0;
  const Vec2 e(0.02, -0.01);
  const Vec2 d = landingShiftForDcmError(e, tau, dwell, eta);
  const Vec2 back = std::exp(-eta * tau) * (1.0 - std::exp(-eta * dwell)) * d;
  EXPECT_NEAR((back - e).norm(), 0.0, 1e-15);
  // Later in the step, the same error needs less; no error, no shift; no dwell, no answer.
  EXPECT_LT(landingShiftForDcmError(e, 0.1, dwell, eta).norm(), d.norm());
  EXPECT_EQ(landingShiftForDcmError(Vec2::Zero(), tau, dwell, eta), Vec2::Zero());
  EXPECT_EQ(landingShiftForDcmError(e, tau, 0.0, eta), Vec2::Zero());
}

TEST(StepAdjustment, ReachIsMeasuredInTheSupportSolesFrame) {
  StepAdjustmentSettings s;
  Footstep support{Foot::Right, Vec3(1.0, 2.0, 0.0), kPi / 2};  // facing +y
  Footstep landing{Foot::Left, Vec3(0.8, 2.2, 0.0), kPi / 2};   // 0.2 to its left, 0.2 ahead
  EXPECT_TRUE(landingInReach(landing, Vec2::Zero(), support, s));
  EXPECT_TRUE(landingInReach(landing, Vec2(0.0, 0.09), support, s));   // 0.29 forward
  EXPECT_FALSE(landingInReach(landing, Vec2(0.0, 0.11), support, s));  // 0.31 forward
  EXPECT_FALSE(landingInReach(landing, Vec2(0.05, 0.0), support, s));  // 0.15 wide: crossing
  EXPECT_TRUE(landingInReach(landing, Vec2(-0.16, 0.0), support, s));  // 0.36 wide
  EXPECT_FALSE(landingInReach(landing, Vec2(-0.17, 0.0), support, s));
  EXPECT_FALSE(landingInReach(landing, Vec2(0.0, -0.36), support, s));  // 0.16 back
  // The right foot's side is the other one.
  Footstep right{Foot::Right, Vec3(1.2, 2.2, 0.0), kPi / 2};
  EXPECT_TRUE(
      landingInReach(right, Vec2::Zero(), Footstep{Foot::Left, support.position, kPi / 2}, s));
  // A planned landing on the wrong side (crossed) stays allowed; crossing farther does not.
  const Footstep leftSupport{Foot::Left, Vec3(0.6, 2.0, 0.0), kPi / 2};
  EXPECT_TRUE(landingInReach(landing, Vec2::Zero(), leftSupport, s));
  EXPECT_FALSE(landingInReach(landing, Vec2(0.05, 0.0), leftSupport, s));
}

TEST(StepAdjustment, ClampingIntoReachKeepsWhatIsInReach) {
  StepAdjustmentSettings s;
  const Footstep support{Foot::Right, Vec3(1.0, 2.0, 0.0), kPi / 2};  // facing +y
  const Footstep landing{Foot::Left, Vec3(0.8, 2.2, 0.0), kPi / 2};   // 0.2 left, 0.2 ahead
  const Vec2 inside(-0.05, 0.05);
  EXPECT_NEAR((clampToReach(landing, inside, support, s) - inside).norm(), 0.0, 1e-12);
  // 0.3 wider (0.5 in all) and 0.2 farther (0.4): brought to 0.36 wide and 0.30 ahead.
  const Vec2 c = clampToReach(landing, Vec2(-0.3, 0.2), support, s);
  EXPECT_NEAR(c.x(), -(s.maxWidth - 0.2), 1e-12);
  EXPECT_NEAR(c.y(), s.reachForward - 0.2, 1e-12);
  EXPECT_TRUE(landingInReach(landing, c, support, s));
  // A planned landing beyond the bounds widens them to itself.
  const Footstep wide{Foot::Left, Vec3(0.55, 2.2, 0.0), kPi / 2};  // 0.45 wide
  EXPECT_TRUE(landingInReach(wide, Vec2::Zero(), support, s));
  EXPECT_FALSE(landingInReach(wide, Vec2(-0.01, 0.0), support, s));
  EXPECT_NEAR((clampToReach(wide, Vec2(-0.1, 0.0), support, s)).norm(), 0.0, 1e-12);
}

TEST(StepAdjustment, TheSearchShrinksTowardTheCurrentShiftUntilFeasible) {
  StepAdjustmentSettings s;
  s.maxShift = 0.2;
  s.searchSteps = 10;
  int calls = 0;
  // Feasible within 0.1 of the origin along x.
  const auto feasible = [&calls](const Vec2& d) {
    ++calls;
    return d.x() <= 0.1 + 1e-12;
  };
  const Vec2 got = feasibleLandingShift(Vec2(0.5, 0.0), Vec2::Zero(), feasible, s);
  EXPECT_NEAR(got.x(), 0.1, 1e-12) << "0.5 bounded to 0.2, then shrunk in tenths";
  EXPECT_EQ(calls, 6);
  EXPECT_EQ(feasibleLandingShift(Vec2(0.05, 0.0), Vec2::Zero(), feasible, s), Vec2(0.05, 0.0));
  const auto never = [](const Vec2&) { return false; };
  EXPECT_EQ(feasibleLandingShift(Vec2(0.05, 0.0), Vec2(0.01, 0.02), never, s), Vec2(0.01, 0.02));
  StepAdjustmentSettings bad;
  bad.minWidth = 0.5;
  EXPECT_FALSE(bad.validate().empty());
  bad = StepAdjustmentSettings{};
  bad.trigger = std::nan("");
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_TRUE(StepAdjustmentSettings{}.validate().empty());
}

TEST(StepAdjustment, AMovedLandingMovesTheBoxFromTheTouchDownOn) {
  const FootstepPlan plan = test::straightPlan(4, 0.2);
  GaitParams p;
  GaitGenerator moved(plan, p), kept(plan, p);
  EXPECT_EQ(moved.landingInProgress(), nullptr) << "no single support at the start";
  EXPECT_FALSE(moved.moveLanding(Vec3::Zero()));
  // Into the first step's single support.
  const double tIn = moved.firstStepTime() + 0.5 * plan.steps[0].singleSupportDuration;
  while (moved.time() < tIn - 1e-9) {
    moved.step();
    kept.step();
  }
  ASSERT_NE(moved.landingInProgress(), nullptr);
  const Vec3 planned = plan.footsteps[2].position;
  EXPECT_NEAR((moved.landingInProgress()->position - planned).norm(), 0.0, 1e-12);
  const Vec3 landing = planned + Vec3(0.04, 0.03, 0.0);
  ASSERT_TRUE(moved.moveLanding(landing));
  EXPECT_NEAR((moved.landingInProgress()->position - landing).norm(), 0.0, 1e-12);
  const double ts = moved.firstStepTime() + plan.startTime(1);
  const double touchdown = ts + plan.steps[0].singleSupportDuration;
  const double nextSs = touchdown + plan.steps[0].doubleSupportDuration;
  const MovingBox& a = moved.movingBox();
  const MovingBox& b = kept.movingBox();
  // Until the touch-down nothing changes; in the next single support the box rests on the moved
  // footstep; once it slides on to the next footstep it is the plan's again.
  for (double t : {tIn, touchdown - 0.01})
    EXPECT_NEAR((a.at(t).center - b.at(t).center).norm(), 0.0, 1e-12) << t;
  EXPECT_NEAR((a.at(nextSs + 0.1).center - landing).norm(), 0.0, 1e-12);
  const double after = moved.firstStepTime() + plan.startTime(3);
  EXPECT_NEAR((a.at(after + 0.05).center - b.at(after + 0.05).center).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.endTime(), b.endTime(), 1e-12);
  // The walk goes on, every QP solved, the ZMP reaching the moved footstep.
  double closest = 1e9;
  while (moved.time() < after) {
    const GaitSample& g = moved.step();
    EXPECT_EQ(g.qpStatus, qp::QpStatus::Optimal) << g.t;
    if (g.t > nextSs) closest = std::min(closest, (g.zmp - landing).head<2>().norm());
  }
  EXPECT_LT(closest, 0.5 * p.boxSize.x());
}

TEST(StepAdjustment, AnAdvancedTouchDownBringsTheRestOfThePlanForward) {
  const FootstepPlan plan = test::straightPlan(4, 0.2);
  GaitParams p;
  GaitGenerator sooner(plan, p), kept(plan, p);
  EXPECT_FALSE(sooner.advanceTouchdown(1.0)) << "no single support at the start";
  const double ts = sooner.firstStepTime() + plan.startTime(1);
  const double tss = plan.steps[0].singleSupportDuration;
  while (sooner.time() < ts + 0.2 - 1e-9) {
    sooner.step();
    kept.step();
  }
  const double earlier = 0.15;
  EXPECT_FALSE(sooner.advanceTouchdown(sooner.time() - 0.01)) << "not in the past";
  ASSERT_TRUE(sooner.advanceTouchdown(ts + tss - earlier));
  EXPECT_NEAR(sooner.restTime(), kept.restTime() - earlier, 1e-9);
  // Single support ends sooner; the box slides to the landing as much earlier; a later step's
  // box is the kept one's shifted in time.
  EXPECT_EQ(sooner.contactsAt(ts + tss - earlier + 0.01).count, 2);
  EXPECT_EQ(kept.contactsAt(ts + tss - earlier + 0.01).count, 1);
  const double later = sooner.firstStepTime() + plan.startTime(3) + 0.1;
  EXPECT_NEAR(
      (sooner.movingBox().at(later - earlier).center - kept.movingBox().at(later).center).norm(),
      0.0, 1e-12);
  // The walk goes on with every QP solved.
  while (!sooner.finished()) EXPECT_EQ(sooner.step().qpStatus, qp::QpStatus::Optimal);
}

TEST(StepAdjustment, ADelayedTouchDownHoldsTheBoxOnTheSupportFootAndPutsTheRestOff) {
  const FootstepPlan plan = test::straightPlan(4, 0.2);
  GaitParams p;
  GaitGenerator later(plan, p), kept(plan, p);
  EXPECT_FALSE(later.delayTouchdown(1.0)) << "no single support at the start";
  const double ts = later.firstStepTime() + plan.startTime(1);
  const double tss = plan.steps[0].singleSupportDuration;
  while (later.time() < ts + 0.4 - 1e-9) {
    later.step();
    kept.step();
  }
  const std::size_t segments = later.movingBox().segments().size();
  const double delay = 0.25;
  EXPECT_FALSE(later.delayTouchdown(ts + tss - 0.05)) << "sooner is not a delay";
  EXPECT_FALSE(later.delayTouchdown(std::numeric_limits<double>::quiet_NaN()));
  // The capture point of the box plan at the touch-down, before and after: the tail of Eq. (15)
  // at now changes by (1 - e^{-eta D}) e^{-eta (T - t)} (c - P_T) (the walk loop's rule).
  const double now = later.time(), T = ts + tss;
  const Vec3 support = plan.footsteps[1].position;
  const Vec3 pT = later.boxCapturePoint(T);
  const Vec3 before = later.boxCapturePoint(now);
  ASSERT_TRUE(later.delayTouchdown(T + delay));
  EXPECT_EQ(later.movingBox().segments().size(), segments) << "the hold is extended in place";
  const Vec3 change = later.boxCapturePoint(now) - before;
  const double eta = p.eta;
  const Vec3 predicted =
      (1.0 - std::exp(-eta * delay)) * std::exp(-eta * (T - now)) * (support - pT);
  EXPECT_NEAR((change - predicted).norm(), 0.0, 1e-9);
  EXPECT_GT(predicted.head<2>().norm(), 1e-3);
  EXPECT_NEAR(later.restTime(), kept.restTime() + delay, 1e-9);
  // Single support lasts longer, the box resting on the support foot; a later step's box is the
  // kept one's shifted in time.
  EXPECT_EQ(later.contactsAt(T + 0.5 * delay).count, 1);
  EXPECT_EQ(kept.contactsAt(T + 0.5 * delay).count, 2);
  EXPECT_NEAR((later.movingBox().at(T + 0.9 * delay).center - support).norm(), 0.0, 1e-12);
  const double after = later.firstStepTime() + plan.startTime(3) + 0.1;
  EXPECT_NEAR(
      (later.movingBox().at(after + delay).center - kept.movingBox().at(after).center).norm(), 0.0,
      1e-12);
  // Left alone, IS-MPC's DCM no longer meets the stability constraint's new tail; moved by the
  // tail's change (as the walk loop does for a DCM error the wait takes), the walk goes on with
  // every QP solved.
  GaitGenerator alone = later;
  int failed = 0;
  for (int k = 0; k < 40; ++k) failed += alone.step().qpStatus != qp::QpStatus::Optimal;
  EXPECT_GT(failed, 0);
  later.resetCom(later.state().com.head<2>(),
                 later.state().comVel.head<2>() + eta * predicted.head<2>());
  while (!later.finished()) EXPECT_EQ(later.step().qpStatus, qp::QpStatus::Optimal);
}

TEST(StepAdjustment, ResettingTheComMovesOnlyTheHorizontalState) {
  const FootstepPlan plan = test::straightPlan(2, 0.2);
  GaitGenerator g(plan);
  for (int k = 0; k < 20; ++k) g.step();
  const LipState before = g.state();
  g.resetCom(Vec2(0.01, -0.02), Vec2(0.3, 0.1));
  EXPECT_EQ(g.state().com.head<2>(), Vec2(0.01, -0.02));
  EXPECT_EQ(g.state().comVel.head<2>(), Vec2(0.3, 0.1));
  EXPECT_EQ(g.state().com.z(), before.com.z());
  EXPECT_EQ(g.state().comVel.z(), before.comVel.z());
  EXPECT_EQ(g.state().zmp, before.zmp);
}

}  // namespace
}  // namespace wos::gait
