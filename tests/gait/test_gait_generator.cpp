// The IS-MPC gait generator on realistic plans: recursive feasibility, the moving box, the ZMP
// velocity limit, the bound of Proposition 1, the true 3D support pyramid, coming to rest.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "plan_builder.hpp"
#include "wos/core/angles.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/planning/plan_io.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

using namespace wos;
using namespace wos::gait;
using wos::gait::test::makePlan;
using wos::gait::test::StepSpec;

namespace {

struct GaitRun {
  std::vector<GaitSample> samples;
  std::vector<ContactSet> contacts;
};

GaitRun runToEnd(GaitGenerator& gen) {
  GaitRun run;
  while (!gen.finished()) {
    const double t = gen.time();
    run.contacts.push_back(gen.contactsAt(t));
    run.samples.push_back(gen.step());
  }
  return run;
}

// Every property the issue asks for, on one run.
void checkRun(const GaitGenerator& gen, const FootstepPlan& plan, const GaitRun& run) {
  const GaitParams& p = gen.params();
  const double vmax = gen.zmpVelocityLimit();
  const Vec3 rest = restOffset(p.eta);
  Vec3 vPeak = Vec3::Zero();
  for (const GaitSample& s : run.samples) vPeak = vPeak.cwiseMax(s.zmpVel.cwiseAbs());
  int singleSupportSamples = 0;
  double minPyramid = 1e9;
  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    const GaitSample& s = run.samples[k];
    ASSERT_EQ(s.qpStatus, qp::QpStatus::Optimal) << "QP at t = " << s.t;
    // ZMP inside the moving box, Eq. (19).
    const double c = std::cos(s.box.yaw), sn = std::sin(s.box.yaw);
    const Vec3 d = s.zmp - s.box.center;
    EXPECT_LE(std::abs(c * d.x() + sn * d.y()), p.boxSize.x() / 2 + 1e-7) << "t = " << s.t;
    EXPECT_LE(std::abs(-sn * d.x() + c * d.y()), p.boxSize.y() / 2 + 1e-7) << "t = " << s.t;
    EXPECT_LE(std::abs(d.z()), p.boxSize.z() / 2 + 1e-7) << "t = " << s.t;
    // ZMP velocity, Eq. (16).
    EXPECT_LE(s.zmpVel.cwiseAbs().maxCoeff(), vmax + 1e-7) << "t = " << s.t;
    // Proposition 1, Eq. (13), with the paper's v_max, and sharper with the realised peak |p_z'|
    // (the closed-loop ZMP satisfies Eq. (12) exactly since it ends at rest).
    const Vec3 off = s.com - s.zmp - rest;
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(std::abs(off(a)), vmax / p.eta + 1e-9) << "t = " << s.t;
      EXPECT_LE(std::abs(off(a)), vPeak(a) / p.eta + 1e-4) << "axis " << a << " t = " << s.t;
    }
    // The ZMP lies in the true 3D support pyramid of Fig. 10.
    const double margin = supportPyramidMargin(s.com, s.zmp, run.contacts[k], p.footprint);
    EXPECT_GE(margin, -1e-9) << "t = " << s.t;
    minPyramid = std::min(minPyramid, margin);
    if (run.contacts[k].count == 1) {
      ++singleSupportSamples;
      // Independent form of the same condition in single support: the ray from the CoM through
      // the ZMP meets the sole plane inside the sole.
      const Footstep& f = run.contacts[k].feet[0];
      const double lambda = (s.com.z() - f.position.z()) / (s.com.z() - s.zmp.z());
      const Vec3 hit = s.com + lambda * (s.zmp - s.com);
      const Vec3 local = hit - f.position;
      const double cf = std::cos(f.theta), sf = std::sin(f.theta);
      EXPECT_LE(std::abs(cf * local.x() + sf * local.y()), p.footprint.length / 2 + 1e-9);
      EXPECT_LE(std::abs(-sf * local.x() + cf * local.y()), p.footprint.width / 2 + 1e-9);
      // And the moving box sits on the support foot.
      EXPECT_LT((s.box.center - f.position).norm(), 1e-9) << "t = " << s.t;
    }
  }
  EXPECT_GT(singleSupportSamples, 0);
  EXPECT_GT(minPyramid, 0.0);
  int maxIt = 0, maxActive = 0;
  Vec3 maxOff = Vec3::Zero();
  for (const GaitSample& s : run.samples) {
    maxIt = std::max(maxIt, s.qpIterations);
    maxActive = std::max(maxActive, s.qpActive);
    maxOff = maxOff.cwiseMax((s.com - s.zmp - rest).cwiseAbs());
  }
  std::printf(
      "  %zu samples; min pyramid margin %.4f m; max |p_c - p_z - g/eta^2| (%.3f %.3f %.3f) m "
      "(Prop. 1: %.3f); peak |p_z'| (%.3f %.3f %.3f) m/s; QP: max %d changes, max %d active\n",
      run.samples.size(), minPyramid, maxOff.x(), maxOff.y(), maxOff.z(), vmax / p.eta, vPeak.x(),
      vPeak.y(), vPeak.z(), maxIt, maxActive);
  // The swing reference is the plan's: at mid-swing of step j it is phi^j at T_ss / 2.
  for (std::size_t j = 0; j < plan.stepCount(); ++j) {
    const double tMid =
        gen.firstStepTime() + plan.startTime(j + 1) + plan.steps[j].singleSupportDuration / 2;
    const auto k = static_cast<std::size_t>(std::lround(tMid / p.delta));
    ASSERT_LT(k, run.samples.size());
    const SwingSample ref =
        plan.steps[j].at(run.samples[k].t - (tMid - plan.steps[j].singleSupportDuration / 2));
    EXPECT_LT((run.samples[k].swing.position - ref.position).norm(), 1e-12);
    EXPECT_EQ(run.samples[k].swingFoot, plan.steps[j].from.foot);
    EXPECT_TRUE(run.samples[k].singleSupport);
  }
  // At rest over the final stance.
  const Footstep& fa = plan.footsteps[plan.footsteps.size() - 2];
  const Footstep& fb = plan.footsteps.back();
  const Vec3 mid = 0.5 * (fa.position + fb.position);
  const LipState& end = gen.state();
  EXPECT_LT((end.zmp - mid).norm(), 1e-3);
  EXPECT_LT((end.com - (mid + rest)).norm(), 1e-3);
  EXPECT_LT(end.comVel.norm(), 1e-3);
}

void walk(const FootstepPlan& plan, const GaitParams& params = {}) {
  ASSERT_TRUE(plan.validate().empty()) << plan.validate();
  GaitGenerator gen(plan, params);
  const GaitRun run = runToEnd(gen);
  checkRun(gen, plan, run);
}

}  // namespace

TEST(GaitGenerator, StartsInStaticEquilibrium) {
  const FootstepPlan plan = test::straightPlan(4, 0.15);
  GaitGenerator gen(plan);
  const GaitSample s = gen.step();
  EXPECT_LT((s.zmp - Vec3(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((s.com - restOffset(3.6)).norm(), 1e-12);
  EXPECT_LT(s.comVel.norm(), 1e-12);
  EXPECT_LT(s.comAcc.norm(), 1e-9);
  EXPECT_FALSE(s.singleSupport);
}

TEST(GaitGenerator, StandingStillStaysAtRest) {
  FootstepPlan plan = makePlan({});
  GaitGenerator gen(plan);
  for (int k = 0; k < 100; ++k) {
    const GaitSample& s = gen.step();
    ASSERT_EQ(s.qpStatus, qp::QpStatus::Optimal);
    EXPECT_LT(s.comVel.norm(), 1e-9);
  }
}

TEST(GaitGenerator, StraightWalking) {
  walk(test::straightPlan(10, 0.2));
}

TEST(GaitGenerator, TurningLeftAndRight) {
  walk(test::turningPlan(12, 0.1, 0.2));
  walk(test::turningPlan(8, 0.05, -0.35));
}

TEST(GaitGenerator, SidewaysAndBackwards) {
  walk(makePlan({{0.0, 0.0, 0.0, 0.3},
                 {0.0, 0.0, 0.0, 0.2},
                 {0.0, 0.0, 0.0, 0.3},
                 {0.0, 0.0, 0.0, 0.2},
                 {-0.08, 0.0, 0.0},
                 {-0.08, 0.0, 0.0},
                 {0.0, 0.0, 0.0}}));
}

TEST(GaitGenerator, WalkingAcrossThePiYawCut) {
  // Start facing almost -x and turn through +-pi.
  std::vector<StepSpec> s;
  for (int i = 0; i < 6; ++i) s.push_back({0.1, 0.2, 0.0});
  s.push_back({0.0, 0.0, 0.0});
  walk(makePlan(s, 0.06, 2.7, Vec3(1.0, -2.0, 0.3)));
}

class Stairs : public ::testing::TestWithParam<double> {};

TEST_P(Stairs, UpAndDown) {
  const double rise = GetParam();
  walk(test::stairsPlan(5, rise));
  walk(test::stairsPlan(5, -rise));
}

INSTANTIATE_TEST_SUITE_P(Heights, Stairs, ::testing::Values(0.08, 0.12, 0.16));

TEST(GaitGenerator, TurningStaircase) {
  std::vector<StepSpec> s{{0.1, 0.0, 0.0}};
  for (int i = 0; i < 6; ++i) s.push_back({0.2, 0.15, 0.1});
  for (int i = 0; i < 6; ++i) s.push_back({0.2, -0.15, -0.1});
  s.push_back({0.0, 0.0, 0.0});
  walk(makePlan(s));
}

TEST(GaitGenerator, ReplacingThePlanEveryStepWithItsOwnRestChangesNothing) {
  // The on-line case: at every step start the rest of the plan is handed over again. With the
  // same content, the gait must be identical to the off-line one.
  const FootstepPlan plan = test::stairsPlan(4, 0.12);
  GaitGenerator offline(plan), online(plan);
  const std::vector<FootstepPlan> rests = test::planRests(plan);
  std::size_t next = 0;
  while (!offline.finished()) {
    if (next < rests.size()) {
      const double ts = online.firstStepTime() + plan.startTime(next + 2);
      if (online.time() >= ts - 0.5 * online.params().delta) {
        online.replacePlan(rests[next], ts);
        ++next;
      }
    }
    const GaitSample a = offline.step();
    const GaitSample& b = online.step();
    ASSERT_EQ(b.qpStatus, qp::QpStatus::Optimal);
    ASSERT_LT((a.com - b.com).norm(), 1e-9) << "t = " << a.t;
    ASSERT_LT((a.zmp - b.zmp).norm(), 1e-9) << "t = " << a.t;
    ASSERT_LT((a.swing.position - b.swing.position).norm(), 1e-12) << "t = " << a.t;
  }
  EXPECT_EQ(next, rests.size());
}

TEST(GaitGenerator, ReplacingThePlanWithANewRouteKeepsBalance) {
  // Walk straight; at the start of step 4 switch to a plan that turns left and climbs.
  const FootstepPlan first = test::straightPlan(8, 0.2);
  GaitGenerator gen(first);
  const std::size_t j = 4;
  const double ts = gen.firstStepTime() + first.startTime(j);
  // The new plan starts from the stance at step j's start: (f^j, f^(j+1)).
  FootstepPlan seed;
  seed.footsteps = {first.footsteps[j - 1], first.footsteps[j]};
  std::vector<StepSpec> turn;
  for (int i = 0; i < 5; ++i) turn.push_back({0.15, 0.25, 0.08});
  turn.push_back({0.0, 0.0, 0.0});
  FootstepPlan second = seed;
  for (const StepSpec& s : turn) {
    const Footstep& sup = second.footsteps.back();
    const Footstep& swg = second.footsteps[second.footsteps.size() - 2];
    const double sign = swg.foot == Foot::Left ? 1.0 : -1.0;
    const double c = std::cos(sup.theta), sn = std::sin(sup.theta);
    Footstep f{
        swg.foot,
        sup.position + Vec3(c * s.forward - sn * sign * 0.2, sn * s.forward + c * sign * 0.2, s.dz),
        wrapAngle(sup.theta + s.dtheta)};
    SwingTrajectory phi;
    phi.from = swg;
    phi.to = f;
    phi.apexHeight = 0.12;
    second.footsteps.push_back(f);
    second.steps.push_back(phi);
  }
  GaitRun run;
  bool replaced = false;
  while (!gen.finished()) {
    if (!replaced && gen.time() >= ts - 0.5 * gen.params().delta) {
      gen.replacePlan(second, ts);
      replaced = true;
    }
    run.contacts.push_back(gen.contactsAt(gen.time()));
    run.samples.push_back(gen.step());
  }
  ASSERT_TRUE(replaced);
  // The checks against `second` (its swing references are sampled after the switch).
  FootstepPlan combined;
  combined.footsteps.assign(first.footsteps.begin(),
                            first.footsteps.begin() + static_cast<long>(j - 1));
  combined.footsteps.insert(combined.footsteps.end(), second.footsteps.begin(),
                            second.footsteps.end());
  combined.steps.assign(first.steps.begin(), first.steps.begin() + static_cast<long>(j - 1));
  combined.steps.insert(combined.steps.end(), second.steps.begin(), second.steps.end());
  ASSERT_TRUE(combined.validate().empty()) << combined.validate();
  checkRun(gen, combined, run);
}

// Fig. 17 on-line: the planner found no plan from the stance a step ends in, and the robot must
// come to rest there instead of taking the next step. Brisk walking (0.25 m steps): the DCM is
// being led on to the next step when the rest is asked for.
class RestAfterAStep : public ::testing::TestWithParam<double> {};

TEST_P(RestAfterAStep, EveryQpIsSolvedAndTheRobotStopsOverTheStance) {
  const double when = GetParam();  // fraction of step j's single support (> 1: double support)
  const FootstepPlan plan = test::straightPlan(8, 0.25);
  GaitGenerator gen(plan);
  const std::size_t j = 4;  // step j (1-based) is the last one walked
  const double stepStart = gen.firstStepTime() + plan.startTime(j);
  const double ss = plan.steps[j - 1].singleSupportDuration;
  const double ts = gen.firstStepTime() + plan.startTime(j + 1);  // where step j + 1 would begin
  FootstepPlan rest;
  rest.footsteps = {plan.footsteps[j], plan.footsteps[j + 1]};
  const Vec3 midpoint = 0.5 * (rest.footsteps[0].position + rest.footsteps[1].position);
  bool replaced = false;
  int failures = 0;
  GaitSample last;
  while (!gen.finished()) {
    if (!replaced && gen.time() >= stepStart + when * ss - 0.5 * gen.params().delta) {
      gen.replacePlan(rest, ts);
      replaced = true;
    }
    last = gen.step();
    if (last.qpStatus != qp::QpStatus::Optimal) ++failures;
    // No step after step j: from its touch-down on both feet stay down.
    if (replaced && last.t > stepStart + ss + 1e-6) {
      ASSERT_FALSE(last.singleSupport) << last.t;
    }
  }
  ASSERT_TRUE(replaced);
  EXPECT_EQ(failures, 0);
  EXPECT_LT((last.zmp - midpoint).head<2>().norm(), 0.005);
  EXPECT_LT((last.com - midpoint).head<2>().norm(), 0.005);
  EXPECT_LT(last.comVel.head<2>().norm(), 0.005);
}

INSTANTIATE_TEST_SUITE_P(During, RestAfterAStep,
                         ::testing::Values(0.2, 0.5, 0.8, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.65));

TEST(GaitGenerator, RejectsBadInput) {
  FootstepPlan bad;
  EXPECT_THROW(GaitGenerator{bad}, std::invalid_argument);
  GaitParams p;
  p.eta = -1.0;
  EXPECT_THROW(GaitGenerator(test::straightPlan(2, 0.1), p), std::invalid_argument);
  GaitGenerator gen(test::straightPlan(2, 0.1));
  gen.step();
  EXPECT_THROW(gen.replacePlan(test::straightPlan(2, 0.1), -1.0), std::invalid_argument);
}

// The planner's plans of the paper's five scenarios (the bundled plans of data/plans/walks/, made
// by `wos plan`; up and down stairs, over the rod, around walls): every property, at every 10 ms.
class ScenarioPlan : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioPlan, EveryPropertyHoldsAtEveryControlStep) {
  const std::string path = std::string(WOS_SOURCE_DIR) + "/data/plans/walks/" + GetParam();
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const FootstepPlan plan = planning::planFromJson(nlohmann::json::parse(in), path);
  ASSERT_GT(plan.stepCount(), 10u);
  walk(plan);
}

INSTANTIATE_TEST_SUITE_P(Paper, ScenarioPlan,
                         ::testing::Values("rod_seed1.json", "ditch_seed1.json",
                                           "corridor_seed1.json", "maze_seed1.json",
                                           "spacious_seed1.json"),
                         [](const auto& p) { return p.param.substr(0, p.param.find('_')); });
