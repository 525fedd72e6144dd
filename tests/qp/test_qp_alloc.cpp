// solve() allocates nothing: counted through a replaced global operator new.

#include <gtest/gtest.h>

#include "wos/qp/dual_active_set.hpp"
#include "wos_test_alloc.hpp"

using namespace wos::qp;

TEST(DualActiveSetAllocation, SolveAllocatesNothing) {
  const int n = 60;
  BandedQp qp({n, 1, 1, 2 * n, 2});
  for (int i = 0; i < n; ++i) {
    qp.setHessian(i, i, 3.0);
    if (i > 0) qp.setHessian(i, i - 1, -1.0);
    qp.gradient()(i) = (i % 7) - 3.0;
    qp.eqMatrix()(0, i) = 1.0 / (1.0 + i);
  }
  qp.eqRhs()(0) = 0.7;
  for (int i = 0; i < n; ++i) {
    qp.setRow(i, i, 1.0, -0.4, 0.4);
    if (i > 0)
      qp.setRow(n + i, i, 1.0, i - 1, -1.0, -0.05, 0.05);
    else
      qp.setRow(n, 0, 1.0, -0.05, 0.05);
  }
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  ASSERT_EQ(solver.solve(qp, sol), QpStatus::Optimal);
  ASSERT_GT(sol.activeCount, 3);
  const wos::test::AllocationScope scope;
  for (int rep = 0; rep < 5; ++rep) {
    qp.eqRhs()(0) = 0.7 + 0.01 * rep;
    ASSERT_EQ(solver.solve(qp, sol, rep % 2 == 1), QpStatus::Optimal);
  }
  EXPECT_EQ(scope.count(), 0u);
  // The counter does count: a vector allocation is seen.
  const wos::test::AllocationScope scope2;
  std::vector<double> v(10);
  EXPECT_GE(scope2.count(), 1u);
  EXPECT_EQ(v.size(), 10u);
}
