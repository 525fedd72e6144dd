#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "wos/pipeline/step_schedule.hpp"
#include "wos_test_alloc.hpp"

namespace wos::pipeline {
namespace {

Footstep footstep(Foot foot, double x, double y, double z, double theta = 0.0) {
  Footstep f;
  f.foot = foot;
  f.position = Vec3(x, y, z);
  f.theta = theta;
  return f;
}

// Stance f^1 (right, the first swing foot) and f^2 (left); three steps, the first two up onto a
// 0.05 m platform; T_ss = 0.6 s, T_ds = 0.4 s each (t_s^2 = 1 s, t_s^3 = 2 s, end 3 s).
FootstepPlan threeSteps(double doubleSupport = 0.4) {
  FootstepPlan plan;
  plan.footsteps = {footstep(Foot::Right, 0.0, -0.1, 0.0), footstep(Foot::Left, 0.0, 0.1, 0.0),
                    footstep(Foot::Right, 0.2, -0.1, 0.05, 0.1),
                    footstep(Foot::Left, 0.4, 0.1, 0.05, 0.2),
                    footstep(Foot::Right, 0.4, -0.1, 0.05, 0.2)};
  for (std::size_t j = 0; j + 2 < plan.footsteps.size(); ++j) {
    SwingTrajectory s;
    s.from = plan.footsteps[j];
    s.to = plan.footsteps[j + 2];
    s.apexHeight = 0.05;
    s.singleSupportDuration = 0.6;
    s.doubleSupportDuration = doubleSupport;
    plan.steps.push_back(s);
  }
  return plan;
}

constexpr double kFirst = 1.5;  // firstStepTime [s]

void expectPose(const Vec3& p, const Vec3& expected) {
  EXPECT_NEAR(p.x(), expected.x(), 1e-12);
  EXPECT_NEAR(p.y(), expected.y(), 1e-12);
  EXPECT_NEAR(p.z(), expected.z(), 1e-12);
}

// A landing rule that records its calls and returns the planned footstep moved by `offset`.
struct OffsetLanding {
  Vec3 offset = Vec3::Zero();
  int* calls = nullptr;
  const SwingTrajectory** seen = nullptr;
  Footstep operator()(const SwingTrajectory& step) const {
    ++*calls;
    if (seen != nullptr) *seen = &step;
    Footstep f = step.to;
    f.position += offset;
    f.theta += 0.03;
    return f;
  }
};

TEST(StepSchedule, StartsAtRestInTheInitialStance) {
  const FootstepPlan plan = threeSteps();
  const StepSchedule s = StepSchedule::atStance(plan, kFirst);
  EXPECT_FALSE(s.swinging);
  EXPECT_EQ(s.nextStep, 0u);
  EXPECT_DOUBLE_EQ(s.nextStepStart, kFirst);
  // Anchors are indexed by foot (0 left, 1 right), not by the plan's order (f^1 is the right).
  EXPECT_EQ(s.anchor[0].foot, Foot::Left);
  EXPECT_EQ(s.anchor[1].foot, Foot::Right);
  expectPose(s.anchor[0].position, plan.footsteps[1].position);
  expectPose(s.anchor[1].position, plan.footsteps[0].position);

  control::IkReference ref;
  ref.left.inContact = false;
  ref.right.inContact = false;
  EXPECT_EQ(s.footReferences(kFirst - 0.5, ref), nullptr);
  EXPECT_TRUE(ref.left.inContact);
  EXPECT_TRUE(ref.right.inContact);
  expectPose(ref.left.position, plan.footsteps[1].position);
  expectPose(ref.right.position, plan.footsteps[0].position);

  FootstepPlan noStance;
  noStance.footsteps = {footstep(Foot::Left, 0, 0, 0)};
  EXPECT_THROW(StepSchedule::atStance(noStance, kFirst), std::invalid_argument);
}

TEST(StepSchedule, LiftOffRebasesTheStepOnTheAnchor) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  // The right foot stands away from f^1 (as measured at a touch-down).
  s.anchor[1] = footstep(Foot::Right, 0.013, -0.118, 0.002, -0.04);
  const double shift = 0.25;  // [s]
  int calls = 0;
  s.advance(kFirst - 0.01, plan, profiles, kFirst, shift, OffsetLanding{Vec3::Zero(), &calls});
  EXPECT_FALSE(s.swinging) << "no lift-off before t_s^1";
  s.advance(kFirst - 0.5e-6, plan, profiles, kFirst, shift, OffsetLanding{Vec3::Zero(), &calls});
  ASSERT_TRUE(s.swinging) << "lift-off within the event tolerance";
  EXPECT_EQ(calls, 0) << "no touch-down without a step in progress";
  EXPECT_EQ(s.nextStep, 1u);
  EXPECT_DOUBLE_EQ(s.swingStart, kFirst);
  EXPECT_DOUBLE_EQ(s.nextStepStart, kFirst + shift + 1.0);  // firstStepTime + shift + t_s^2
  EXPECT_EQ(s.profile, nullptr);
  EXPECT_EQ(s.swing.from.foot, Foot::Right);
  expectPose(s.swing.from.position, s.anchor[1].position);
  EXPECT_DOUBLE_EQ(s.swing.from.theta, -0.04);
  expectPose(s.swing.to.position, plan.footsteps[2].position);

  // The swing foot starts at the anchor and ends at f^3; the left foot holds its anchor.
  control::IkReference ref;
  const control::FootReference* swing = s.footReferences(kFirst, ref);
  ASSERT_EQ(swing, &ref.right);
  EXPECT_FALSE(ref.right.inContact);
  expectPose(ref.right.position, s.anchor[1].position);
  EXPECT_NEAR(ref.right.yaw, -0.04, 1e-12);
  EXPECT_TRUE(ref.left.inContact);
  expectPose(ref.left.position, plan.footsteps[1].position);
  EXPECT_EQ(ref.left.velocity, Vec3::Zero());
  const double mid = kFirst + 0.3;
  s.footReferences(mid, ref);
  const SwingSample atMid = s.swing.at(0.3);
  expectPose(ref.right.position, atMid.position);
  expectPose(ref.right.velocity, atMid.velocity);
  EXPECT_GT(ref.right.position.z(), 0.05 + 0.04) << "near the apex above the platform";
  s.footReferences(kFirst + 0.6, ref);
  expectPose(ref.right.position, plan.footsteps[2].position);
  EXPECT_NEAR(ref.right.yaw, 0.1, 1e-12);
}

TEST(StepSchedule, TouchDownReanchorsTheLandedFootWhereTheLandingSays) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  int calls = 0;
  const SwingTrajectory* seen = nullptr;
  const OffsetLanding landing{Vec3(0.01, 0.02, 0.0), &calls, &seen};
  s.advance(kFirst, plan, profiles, kFirst, 0.0, landing);
  ASSERT_TRUE(s.swinging);
  s.advance(kFirst + 0.6 - 1e-3, plan, profiles, kFirst, 0.0, landing);
  EXPECT_TRUE(s.swinging);
  EXPECT_EQ(calls, 0) << "no touch-down before the end of single support";
  s.advance(kFirst + 0.6, plan, profiles, kFirst, 0.0, landing);
  EXPECT_FALSE(s.swinging);
  EXPECT_EQ(calls, 1);
  ASSERT_NE(seen, nullptr);
  expectPose(seen->to.position, plan.footsteps[2].position);
  // The right foot now stands at the landing's pose, not at the plan's.
  expectPose(s.anchor[1].position, plan.footsteps[2].position + Vec3(0.01, 0.02, 0.0));
  EXPECT_NEAR(s.anchor[1].theta, 0.13, 1e-12);
  expectPose(s.anchor[0].position, plan.footsteps[1].position);
  control::IkReference ref;
  EXPECT_EQ(s.footReferences(kFirst + 0.7, ref), nullptr);
  EXPECT_TRUE(ref.right.inContact);
  expectPose(ref.right.position, s.anchor[1].position);

  // Double support until t_s^2 = 1 s after the first step began; then the left foot lifts off.
  s.advance(kFirst + 0.9, plan, profiles, kFirst, 0.0, landing);
  EXPECT_FALSE(s.swinging);
  EXPECT_EQ(calls, 1);
  s.advance(kFirst + 1.0, plan, profiles, kFirst, 0.0, landing);
  ASSERT_TRUE(s.swinging);
  EXPECT_EQ(s.swing.from.foot, Foot::Left);
  EXPECT_EQ(s.nextStep, 2u);
  // The right foot, the support, holds the re-anchored pose during this step.
  const control::FootReference* swing = s.footReferences(kFirst + 1.3, ref);
  ASSERT_EQ(swing, &ref.left);
  EXPECT_TRUE(ref.right.inContact);
  expectPose(ref.right.position, plan.footsteps[2].position + Vec3(0.01, 0.02, 0.0));

  // The roll-out's rule lands the foot exactly on the plan.
  StepSchedule planned = StepSchedule::atStance(plan, kFirst);
  planned.advance(kFirst, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  planned.advance(kFirst + 0.6, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  EXPECT_FALSE(planned.swinging);
  expectPose(planned.anchor[1].position, plan.footsteps[2].position);
  EXPECT_DOUBLE_EQ(planned.anchor[1].theta, 0.1);
}

TEST(StepSchedule, HeightProfileOverridesTheSwingHeight) {
  const FootstepPlan plan = threeSteps();
  std::vector<SwingHeightProfile> profiles(plan.stepCount());
  // z(tau) = 0.2 - 0.8 (tau - 1/2)^2 sampled every 1/8: its Hermite interpolation is exact inside
  // (central differences are exact for a parabola); only the end intervals differ.
  for (int k = 0; k <= 8; ++k) {
    const double tau = k / 8.0;
    profiles[0].z.push_back(0.2 - 0.8 * (tau - 0.5) * (tau - 0.5));
  }
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  s.advance(kFirst, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  ASSERT_TRUE(s.swinging);
  EXPECT_EQ(s.profile, &profiles[0]);
  control::IkReference ref;
  const double T = 0.6;
  s.footReferences(kFirst + 0.25 * T, ref);  // tau = 1/4
  const SwingSample sample = s.swing.at(0.25 * T);
  EXPECT_NEAR(ref.right.position.z(), 0.15, 1e-12);
  EXPECT_NEAR(ref.right.velocity.z(), 0.4 / T, 1e-12);              // dz/dtau / T_ss [m/s]
  EXPECT_NEAR(ref.right.position.x(), sample.position.x(), 1e-12);  // horizontal motion unchanged
  EXPECT_NEAR(ref.right.position.y(), sample.position.y(), 1e-12);
  EXPECT_NEAR(ref.right.velocity.x(), sample.velocity.x(), 1e-12);
  EXPECT_GT(std::abs(ref.right.position.z() - sample.position.z()), 1e-3);
  s.footReferences(kFirst + 0.75 * T, ref);  // tau = 3/4
  EXPECT_NEAR(ref.right.position.z(), 0.15, 1e-12);
  EXPECT_NEAR(ref.right.velocity.z(), -0.4 / T, 1e-12);

  // The next step has no profile: its z is the trajectory's own.
  s.advance(kFirst + T, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  s.advance(kFirst + 1.0, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  ASSERT_TRUE(s.swinging);
  EXPECT_EQ(s.profile, nullptr);
  s.footReferences(kFirst + 1.0 + 0.25 * T, ref);
  EXPECT_NEAR(ref.left.position.z(), s.swing.at(0.25 * T).position.z(), 1e-12);

  // A moved profile vector: the step in progress is re-pointed at its copy.
  std::vector<SwingHeightProfile> moved = profiles;
  moved[1].z = {0.0, 0.3, 0.05};
  s.rebindProfile(moved);
  EXPECT_EQ(s.profile, &moved[1]);
}

TEST(StepSchedule, RunsThePlanToItsEnd) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  int liftOffs = 0;
  bool was = false;
  for (int k = 0; k <= 500; ++k) {  // 0..5 s every 10 ms
    const double t = kFirst + 0.01 * k;
    s.advance(t, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
    if (s.swinging && !was) ++liftOffs;
    was = s.swinging;
  }
  EXPECT_EQ(liftOffs, 3);
  EXPECT_FALSE(s.swinging);
  EXPECT_EQ(s.nextStep, plan.stepCount());
  EXPECT_NEAR(s.nextStepStart, kFirst + plan.duration(), 1e-12);  // the end of the last step
  expectPose(s.anchor[0].position, plan.footsteps[3].position);
  expectPose(s.anchor[1].position, plan.footsteps[4].position);
}

TEST(StepSchedule, WithoutDoubleSupportTouchDownAndLiftOffCoincide) {
  const FootstepPlan plan = threeSteps(0.0);
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  int calls = 0;
  const OffsetLanding landing{Vec3(0.0, 0.01, 0.0), &calls};
  s.advance(kFirst, plan, profiles, kFirst, 0.0, landing);
  s.advance(kFirst + 0.6, plan, profiles, kFirst, 0.0, landing);
  EXPECT_EQ(calls, 1);
  ASSERT_TRUE(s.swinging);
  EXPECT_EQ(s.swing.from.foot, Foot::Left);
  EXPECT_DOUBLE_EQ(s.swingStart, kFirst + 0.6);
  expectPose(s.anchor[1].position, plan.footsteps[2].position + Vec3(0.0, 0.01, 0.0));
}

TEST(StepSchedule, ACopyRunsOnItsOwn) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  s.advance(kFirst, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  StepSchedule rollout = s;
  rollout.advance(kFirst + 0.6, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  rollout.advance(kFirst + 1.0, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  EXPECT_EQ(rollout.nextStep, 2u);
  EXPECT_TRUE(s.swinging);
  EXPECT_EQ(s.nextStep, 1u);
  EXPECT_EQ(s.swing.from.foot, Foot::Right);
  expectPose(s.anchor[1].position, plan.footsteps[0].position);
}

// The schedule of `plan` at the lift-off of its first step (the right foot), at kFirst.
StepSchedule liftedOff(const FootstepPlan& plan, const std::vector<SwingHeightProfile>& profiles) {
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  int calls = 0;
  s.advance(kFirst, plan, profiles, kFirst, 0.0, OffsetLanding{Vec3::Zero(), &calls});
  return s;
}

TEST(StepSchedule, AMovedLandingIsReachedSmoothlyAndTheNextLiftOffForgetsIt) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = liftedOff(plan, profiles);
  ASSERT_TRUE(s.swinging);
  control::IkReference before, after;
  const double t0 = kFirst + 0.2, end = kFirst + 0.55;  // T_ss = 0.6 s
  s.footReferences(t0, before);
  const Vec2 shift(0.03, -0.05);
  s.shiftLanding(t0, shift, end);
  // Continuous where it starts: same position and velocity as before the move.
  s.footReferences(t0, after);
  expectPose(after.right.position, before.right.position);
  expectPose(after.right.velocity, before.right.velocity);
  // At the end of the blend and after it, the foot is on the planned landing moved by the shift,
  // at rest sideways; half-way it is in between, moving toward it.
  const SwingSample planned = s.swing.at(0.6);
  s.footReferences(kFirst + 0.6, after);
  EXPECT_NEAR(after.right.position.x(), planned.position.x() + shift.x(), 1e-12);
  EXPECT_NEAR(after.right.position.y(), planned.position.y() + shift.y(), 1e-12);
  Vec2 at, rate;
  s.landingShiftAt(end, at, rate);
  EXPECT_NEAR((at - shift).norm(), 0.0, 1e-12);
  EXPECT_NEAR(rate.norm(), 0.0, 1e-12);
  s.landingShiftAt(0.5 * (t0 + end), at, rate);
  EXPECT_NEAR((at - 0.5 * shift).norm(), 0.0, 1e-12) << "a symmetric quintic from rest";
  EXPECT_GT(rate.dot(shift), 0.0);
  // A second move mid-way starts from where the first one is, with its rate.
  Vec2 midShift, midRate;
  const double t1 = kFirst + 0.4;
  s.landingShiftAt(t1, midShift, midRate);
  s.shiftLanding(t1, Vec2(0.0, -0.08), end);
  Vec2 again, againRate;
  s.landingShiftAt(t1, again, againRate);
  EXPECT_NEAR((again - midShift).norm(), 0.0, 1e-12);
  EXPECT_NEAR((againRate - midRate).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.landing().position.y(), plan.footsteps[2].position.y() - 0.08, 1e-12);
  // The landed foot's anchor comes from the landing rule; the next step starts unshifted.
  s.advance(kFirst + 0.6, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  s.advance(kFirst + 1.0, plan, profiles, kFirst, 0.0, StepSchedule::PlannedLanding{});
  ASSERT_TRUE(s.swinging);
  EXPECT_EQ(s.shiftTo, Vec2::Zero());
  s.landingShiftAt(kFirst + 1.3, at, rate);
  EXPECT_EQ(at, Vec2::Zero());
}

TEST(StepSchedule, AnAdvancedTouchDownRunsTheRestOfTheSwingFaster) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = liftedOff(plan, profiles);
  ASSERT_TRUE(s.swinging);
  EXPECT_DOUBLE_EQ(s.touchdownTime(), kFirst + 0.6);
  const double next = s.nextStepStart;
  const double t0 = kFirst + 0.2;
  control::IkReference before, after;
  s.footReferences(t0, before);
  s.advanceTouchdown(t0, kFirst + 0.4);  // 0.4 s of trajectory left in 0.2 s
  EXPECT_NEAR(s.touchdownTime(), kFirst + 0.4, 1e-12);
  EXPECT_NEAR(s.nextStepStart, next - 0.2, 1e-12);
  EXPECT_NEAR(s.warpRate, 2.0, 1e-12);
  // Continuous in position; the velocity is the trajectory's, twice as fast.
  s.footReferences(t0, after);
  expectPose(after.right.position, before.right.position);
  expectPose(after.right.velocity, 2.0 * before.right.velocity);
  // Half-way through the new remainder the foot is where the trajectory is at 0.4 s.
  s.footReferences(kFirst + 0.3, after);
  expectPose(after.right.position, s.swing.at(0.4).position);
  EXPECT_FALSE(s.touchdownDue(kFirst + 0.39));
  EXPECT_TRUE(s.touchdownDue(kFirst + 0.4));
  // Later is no advance; the next lift-off starts at the warp's identity.
  s.advanceTouchdown(kFirst + 0.3, kFirst + 0.5);
  EXPECT_NEAR(s.touchdownTime(), kFirst + 0.4, 1e-12);
  s.advance(kFirst + 0.4, plan, profiles, kFirst, -0.2, StepSchedule::PlannedLanding{});
  EXPECT_FALSE(s.swinging);
  s.advance(s.nextStepStart, plan, profiles, kFirst, -0.2, StepSchedule::PlannedLanding{});
  ASSERT_TRUE(s.swinging);
  EXPECT_DOUBLE_EQ(s.warpRate, 1.0);
  EXPECT_NEAR(s.touchdownTime(), s.swingStart + 0.6, 1e-12);
}

TEST(StepSchedule, ADelayedTouchDownRunsTheRestOfTheSwingSlower) {
  const FootstepPlan plan = threeSteps();
  const std::vector<SwingHeightProfile> profiles(plan.stepCount());
  StepSchedule s = liftedOff(plan, profiles);
  ASSERT_TRUE(s.swinging);
  const double next = s.nextStepStart;
  const double t0 = kFirst + 0.4;
  control::IkReference before, after;
  s.footReferences(t0, before);
  s.delayTouchdown(t0, kFirst + 0.5);  // sooner: not a delay
  EXPECT_DOUBLE_EQ(s.touchdownTime(), kFirst + 0.6);
  s.delayTouchdown(t0, kFirst + 0.8);  // 0.2 s of trajectory left in 0.4 s
  EXPECT_NEAR(s.touchdownTime(), kFirst + 0.8, 1e-12);
  EXPECT_NEAR(s.nextStepStart, next + 0.2, 1e-12);
  EXPECT_NEAR(s.warpRate, 0.5, 1e-12);
  // Continuous in position; the velocity is the trajectory's, half as fast.
  s.footReferences(t0, after);
  expectPose(after.right.position, before.right.position);
  expectPose(after.right.velocity, 0.5 * before.right.velocity);
  s.footReferences(kFirst + 0.6, after);
  expectPose(after.right.position, s.swing.at(0.5).position);
  EXPECT_FALSE(s.touchdownDue(kFirst + 0.79));
  EXPECT_TRUE(s.touchdownDue(kFirst + 0.8));
  // A second delay adds to the first.
  s.delayTouchdown(kFirst + 0.6, kFirst + 0.9);
  EXPECT_NEAR(s.touchdownTime(), kFirst + 0.9, 1e-12);
  EXPECT_NEAR(s.nextStepStart, next + 0.3, 1e-12);
  s.footReferences(kFirst + 0.9, after);
  expectPose(after.right.position, s.swing.at(0.6).position);
}

TEST(StepSchedule, AllocatesNothing) {
  const FootstepPlan plan = threeSteps();
  std::vector<SwingHeightProfile> profiles(plan.stepCount());
  profiles[1].z = {0.0, 0.2, 0.05};
  StepSchedule s = StepSchedule::atStance(plan, kFirst);
  control::IkReference ref;
  int calls = 0;
  double zSum = 0.0;
  const wos::test::AllocationScope scope;
  for (int k = 0; k <= 2500; ++k) {  // every 2 ms
    const double t = kFirst + 0.002 * k;
    s.advance(t, plan, profiles, kFirst, 0.0, [&calls](const SwingTrajectory& step) {
      ++calls;
      return step.to;
    });
    if (const control::FootReference* f = s.footReferences(t, ref)) zSum += f->position.z();
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(calls, 3);
  EXPECT_GT(zSum, 0.0);
}

}  // namespace
}  // namespace wos::pipeline
