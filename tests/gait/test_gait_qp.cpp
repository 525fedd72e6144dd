// Real IS-MPC QPs against ALGLIB: the same optimum, constraints satisfied, infeasibility reported.

#include <gtest/gtest.h>

#include "alglib_reference.hpp"
#include "plan_builder.hpp"
#include "wos/gait/gait_generator.hpp"

using namespace wos;
using namespace wos::gait;
using qp::test::AlglibAlgo;
using qp::test::solveWithAlglib;

TEST(GaitQp, RealInstancesMatchAlglib) {
  for (const bool tight : {false, true}) {
    const FootstepPlan plan = tight ? test::tightPlan() : test::stairsPlan(4, 0.16);
    GaitGenerator gen(plan, tight ? test::tightParams() : GaitParams{});
    int compared = 0, withActive = 0;
    while (!gen.finished()) {
      const GaitSample& s = gen.step();
      ASSERT_EQ(s.qpStatus, qp::QpStatus::Optimal) << "t = " << s.t;
      const long k = std::lround(s.t / gen.params().delta);
      if (k % 97 != 0 && s.qpActive == 0) continue;
      if (compared >= 10) continue;
      const qp::BandedQp& q = gen.lastQp();
      const auto ref = solveWithAlglib(q, AlglibAlgo::DenseIpm);
      ASSERT_TRUE(ref.success()) << "ALGLIB code " << ref.terminationType << " at t = " << s.t;
      const Eigen::VectorXd& x = gen.lastSolution().x;
      EXPECT_LT((x - ref.x).lpNorm<Eigen::Infinity>(), 2e-6) << "t = " << s.t;  // [m]
      EXPECT_LT(q.maxViolation(x), 1e-8) << "t = " << s.t;
      EXPECT_LE(q.objective(x), q.objective(ref.x) + 1e-7 * (1.0 + std::abs(q.objective(x))));
      ++compared;
      withActive += s.qpActive > 0;
    }
    EXPECT_GE(compared, 10);
    if (tight) {
      EXPECT_GE(withActive, 3) << "the tight variant must exercise active constraints";
    }
  }
}

TEST(GaitQp, TightVariantStaysFeasibleAndInsideTheBox) {
  const GaitParams p = test::tightParams();
  GaitGenerator gen(test::tightPlan(), p);
  int active = 0, maxActive = 0, maxChanges = 0;
  while (!gen.finished()) {
    const GaitSample& s = gen.step();
    ASSERT_EQ(s.qpStatus, qp::QpStatus::Optimal) << "t = " << s.t;
    const double c = std::cos(s.box.yaw), sn = std::sin(s.box.yaw);
    const Vec3 d = s.zmp - s.box.center;
    EXPECT_LE(std::abs(c * d.x() + sn * d.y()), p.boxSize.x() / 2 + 1e-7);
    EXPECT_LE(std::abs(-sn * d.x() + c * d.y()), p.boxSize.y() / 2 + 1e-7);
    EXPECT_LE(std::abs(d.z()), p.boxSize.z() / 2 + 1e-7);
    EXPECT_LE(s.zmpVel.cwiseAbs().maxCoeff(), p.zmpVelocityLimit + 1e-7);
    active += s.qpActive > 0;
    maxActive = std::max(maxActive, s.qpActive);
    maxChanges = std::max(maxChanges, s.qpIterations);
  }
  std::printf("  tight variant: %d steps with active rows, at most %d active, %d changes\n", active,
              maxActive, maxChanges);
  EXPECT_GT(active, 50);
}

TEST(GaitQp, InfeasibleInstanceIsReported) {
  // A real instance whose stability constraint asks for a DCM 1 m away: no ZMP in the boxes can
  // satisfy it.
  GaitGenerator gen(test::straightPlan(4, 0.2));
  for (int k = 0; k < 120; ++k) gen.step();
  qp::BandedQp q = gen.lastQp();
  q.eqRhs()(0) += 1.0;
  qp::DualActiveSetSolver solver(q.dims());
  qp::QpSolution sol(q.dims());
  EXPECT_EQ(solver.solve(q, sol), qp::QpStatus::Infeasible);
  EXPECT_TRUE(solveWithAlglib(q, AlglibAlgo::DenseIpm).infeasible());
  // And warm-started from the real active set as well.
  EXPECT_EQ(solver.solve(q, sol, true), qp::QpStatus::Infeasible);
}
