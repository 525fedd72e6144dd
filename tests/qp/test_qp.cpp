// Tests of the dual active-set solver: banded Cholesky, random QPs against ALGLIB, KKT conditions,
// warm starts, infeasibility certificates.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <random>

#include "alglib_reference.hpp"
#include "wos/qp/banded_cholesky.hpp"
#include "wos/qp/dual_active_set.hpp"

using namespace wos::qp;
using wos::qp::test::AlglibAlgo;
using wos::qp::test::solveWithAlglib;

namespace {

Eigen::MatrixXd denseHessian(const BandedQp& qp) {
  const int n = qp.dims().n;
  Eigen::MatrixXd h(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) h(i, j) = qp.hessian(i, j);
  return h;
}

// A random feasible QP: banded SPD H, random rows built around a feasible point x0.
BandedQp randomQp(std::mt19937& rng, int n, int p, int nEq, int nIneq, int maxNnz,
                  bool equalityRows = true) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  BandedQp qp({n, p, nEq, nIneq, maxNnz});
  for (int j = 0; j < n; ++j)
    for (int d = 1; d <= p && j + d < n; ++d) qp.setHessian(j + d, j, normal(rng));
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = std::max(0, i - p); j <= std::min(n - 1, i + p); ++j)
      if (j != i) s += std::abs(qp.hessian(i, j));
    qp.setHessian(i, i, s + 0.1 + 2.0 * uni(rng));
  }
  for (int i = 0; i < n; ++i) qp.gradient()(i) = 3.0 * normal(rng);
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0(i) = normal(rng);
  for (int i = 0; i < nEq; ++i) {
    for (int j = 0; j < n; ++j) qp.eqMatrix()(i, j) = normal(rng);
    qp.eqRhs()(i) = qp.eqMatrix().row(i).dot(x0);
  }
  std::vector<int> cols(static_cast<std::size_t>(maxNnz));
  std::vector<double> vals(static_cast<std::size_t>(maxNnz));
  for (int r = 0; r < nIneq; ++r) {
    const int nnz = 1 + static_cast<int>(uni(rng) * maxNnz) % maxNnz;
    for (int k = 0; k < nnz; ++k) {
      int c;
      bool fresh;
      do {
        c = static_cast<int>(uni(rng) * n) % n;
        fresh = true;
        for (int m = 0; m < k; ++m) fresh = fresh && cols[static_cast<std::size_t>(m)] != c;
      } while (!fresh);
      cols[static_cast<std::size_t>(k)] = c;
      vals[static_cast<std::size_t>(k)] = normal(rng);
    }
    double v = 0.0;
    for (int k = 0; k < nnz; ++k)
      v += vals[static_cast<std::size_t>(k)] * x0(cols[static_cast<std::size_t>(k)]);
    const double kind = uni(rng);
    double lo = v - uni(rng), up = v + uni(rng);
    if (kind < 0.25)
      up = kInf;
    else if (kind < 0.5)
      lo = -kInf;
    else if (kind < 0.55 && equalityRows)
      lo = up = v;  // an equality written as a two-sided row
    qp.setRow(r, std::span<const int>(cols.data(), static_cast<std::size_t>(nnz)),
              std::span<const double>(vals.data(), static_cast<std::size_t>(nnz)), lo, up);
  }
  return qp;
}

// Checks the KKT conditions of `sol` directly from the problem data.
void expectKkt(const BandedQp& qp, const QpSolution& sol, double tol) {
  const QpDims& d = qp.dims();
  Eigen::VectorXd grad(d.n);
  qp.multiplyHessian(sol.x, grad);
  grad += qp.gradient();
  grad += qp.eqMatrix().transpose() * sol.yEq;
  for (int r = 0; r < d.nIneq; ++r)
    for (int k = 0; k < qp.rowNnz(r); ++k) grad(qp.rowCol(r, k)) += qp.rowVal(r, k) * sol.yIneq(r);
  EXPECT_LT(grad.lpNorm<Eigen::Infinity>(), tol) << "stationarity";
  EXPECT_LT(qp.maxViolation(sol.x), tol) << "primal feasibility";
  for (int r = 0; r < d.nIneq; ++r) {
    const double ax = qp.rowDot(r, sol.x);
    if (sol.yIneq(r) > 0.0) {
      EXPECT_NEAR(ax, qp.upper(r), tol) << "complementarity, row " << r;
    }
    if (sol.yIneq(r) < 0.0) {
      EXPECT_NEAR(ax, qp.lower(r), tol) << "complementarity, row " << r;
    }
  }
}

}  // namespace

TEST(BandedCholesky, MatchesDenseCholesky) {
  std::mt19937 rng(1);
  for (int n : {1, 2, 7, 40})
    for (int p : {0, 1, 3}) {
      BandedQp qp = randomQp(rng, n, p, 0, 0, 1);
      BandedCholesky chol(n, p);
      ASSERT_TRUE(chol.factor(qp.hessianBand()));
      const Eigen::MatrixXd h = denseHessian(qp);
      Eigen::VectorXd b = Eigen::VectorXd::Random(n);
      Eigen::VectorXd x = b;
      chol.solveInPlace(x);
      EXPECT_LT((h * x - b).norm(), 1e-10 * (1.0 + b.norm()));
      // A right-hand side with leading zeros, using the start hint.
      Eigen::VectorXd b2 = b;
      b2.head(n / 2).setZero();
      Eigen::VectorXd x2 = b2;
      chol.solveInPlace(x2, n / 2);
      EXPECT_LT((h * x2 - b2).norm(), 1e-10 * (1.0 + b2.norm()));
    }
}

TEST(BandedCholesky, SolvesOnlyTheTouchedIndependentBlock) {
  // Three decoupled tridiagonal blocks of 5 (the three axes of the IS-MPC QP, in miniature).
  std::mt19937 rng(4);
  BandedQp qp = randomQp(rng, 15, 1, 0, 0, 1);
  qp.setHessian(5, 4, 0.0);
  qp.setHessian(10, 9, 0.0);
  BandedCholesky chol(15, 1);
  ASSERT_TRUE(chol.factor(qp.hessianBand()));
  EXPECT_EQ(chol.blockBegin(7), 5);
  EXPECT_EQ(chol.blockEnd(7), 10);
  EXPECT_EQ(chol.blockEnd(14), 15);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(15);
  b(6) = 1.0;
  b(8) = -2.0;
  Eigen::VectorXd x = b;
  chol.solveInPlace(x, 6, 8);
  EXPECT_LT((denseHessian(qp) * x - b).norm(), 1e-12);
  EXPECT_EQ(x.head(5).norm(), 0.0);
  EXPECT_EQ(x.tail(5).norm(), 0.0);
}

TEST(BandedCholesky, RejectsIndefiniteMatrix) {
  Eigen::MatrixXd band(2, 3);
  band << 1.0, 1.0, 1.0, 2.0, 0.0, 0.0;  // [[1,2,0],[2,1,0],[0,0,1]] is indefinite
  BandedCholesky chol(3, 1);
  EXPECT_FALSE(chol.factor(band));
}

TEST(DualActiveSet, RandomInstancesMatchAlglib) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> nDist(3, 30), pDist(0, 3), eqDist(0, 2);
  int activeTotal = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = nDist(rng), p = std::min(pDist(rng), n - 1);
    const int nEq = std::min(eqDist(rng), n - 1);
    const int nIneq = static_cast<int>(rng() % static_cast<unsigned>(3 * n + 1));
    const BandedQp qp = randomQp(rng, n, p, nEq, nIneq, 3);
    QpSolution sol(qp.dims());
    DualActiveSetSolver solver(qp.dims());
    ASSERT_EQ(solver.solve(qp, sol), QpStatus::Optimal) << "trial " << trial;
    expectKkt(qp, sol, 1e-7);
    activeTotal += sol.activeCount;
    const auto ref = solveWithAlglib(qp, AlglibAlgo::DenseIpm);
    ASSERT_TRUE(ref.success()) << "ALGLIB failed, code " << ref.terminationType;
    const double scale = 1.0 + sol.x.lpNorm<Eigen::Infinity>();
    EXPECT_LT((sol.x - ref.x).lpNorm<Eigen::Infinity>(), 1e-5 * scale) << "trial " << trial;
    EXPECT_LT(qp.objective(sol.x), qp.objective(ref.x) + 1e-8 * (1.0 + std::abs(sol.objective)))
        << "trial " << trial;
  }
  EXPECT_GT(activeTotal, 150) << "the instances should exercise active constraints";
}

TEST(DualActiveSet, AgreesWithAlglibDenseAul) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const BandedQp qp = randomQp(rng, 12, 2, 1, 30, 2, false);
    QpSolution sol(qp.dims());
    DualActiveSetSolver solver(qp.dims());
    ASSERT_EQ(solver.solve(qp, sol), QpStatus::Optimal);
    const auto ref = solveWithAlglib(qp, AlglibAlgo::DenseAul);
    ASSERT_TRUE(ref.success()) << ref.terminationType;
    EXPECT_LT((sol.x - ref.x).lpNorm<Eigen::Infinity>(), 1e-5) << "trial " << trial;
  }
}

TEST(DualActiveSet, WarmStartFromAnyGuessGivesTheSameOptimum) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const BandedQp qp = randomQp(rng, 20, 1, 1, 50, 2);
    DualActiveSetSolver solver(qp.dims());
    QpSolution cold(qp.dims());
    ASSERT_EQ(solver.solve(qp, cold), QpStatus::Optimal);
    // Exact guess: no active-set change is needed.
    QpSolution warm(qp.dims());
    warm.active = cold.active;
    ASSERT_EQ(solver.solve(qp, warm, true), QpStatus::Optimal);
    EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_EQ(warm.iterations, 0);
    // A corrupted guess: random rows flipped, added or removed.
    QpSolution bad(qp.dims());
    bad.active = cold.active;
    for (auto& s : bad.active) {
      const double u = uni(rng);
      if (u < 0.15)
        s = RowState::AtUpper;
      else if (u < 0.3)
        s = RowState::AtLower;
      else if (u < 0.4)
        s = RowState::Inactive;
    }
    ASSERT_EQ(solver.solve(qp, bad, true), QpStatus::Optimal);
    EXPECT_LT((bad.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
    expectKkt(qp, bad, 1e-7);
  }
}

TEST(DualActiveSet, UnconstrainedAndEqualityOnly) {
  std::mt19937 rng(5);
  const BandedQp qp = randomQp(rng, 10, 2, 2, 0, 1);
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  ASSERT_EQ(solver.solve(qp, sol), QpStatus::Optimal);
  // Closed form: the KKT system [H E^T; E 0].
  const int n = 10;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 2, n + 2);
  kkt.topLeftCorner(n, n) = denseHessian(qp);
  kkt.topRightCorner(n, 2) = qp.eqMatrix().transpose();
  kkt.bottomLeftCorner(2, n) = qp.eqMatrix();
  Eigen::VectorXd rhs(n + 2);
  rhs << -qp.gradient(), qp.eqRhs();
  const Eigen::VectorXd ref = kkt.lu().solve(rhs);
  EXPECT_LT((sol.x - ref.head(n)).norm(), 1e-10);
  EXPECT_LT((sol.yEq - ref.tail(2)).norm(), 1e-8);
}

TEST(DualActiveSet, DetectsInfeasibleTriangle) {
  // x0 + x1 >= 1, x0 <= 0, x1 <= 0.
  BandedQp qp({3, 1, 0, 3, 2});
  for (int i = 0; i < 3; ++i) qp.setHessian(i, i, 1.0);
  qp.setRow(0, 0, 1.0, 1, 1.0, 1.0, kInf);
  qp.setRow(1, 0, 1.0, -kInf, 0.0);
  qp.setRow(2, 1, 1.0, -kInf, 0.0);
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::Infeasible);
  EXPECT_TRUE(solveWithAlglib(qp, AlglibAlgo::DenseIpm).infeasible());
}

TEST(DualActiveSet, DetectsInfeasibleEqualityAgainstBounds) {
  // sum x = 10 with 0 <= x_i <= 1 for 6 variables.
  const int n = 6;
  BandedQp qp({n, 0, 1, n, 1});
  for (int i = 0; i < n; ++i) {
    qp.setHessian(i, i, 1.0 + i);
    qp.eqMatrix()(0, i) = 1.0;
    qp.setRow(i, i, 1.0, 0.0, 1.0);
  }
  qp.eqRhs()(0) = 10.0;
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::Infeasible);
  EXPECT_TRUE(solveWithAlglib(qp, AlglibAlgo::DenseIpm).infeasible());
  // Loosen to sum x = 5.5: feasible, and both agree.
  qp.eqRhs()(0) = 5.5;
  ASSERT_EQ(solver.solve(qp, sol), QpStatus::Optimal);
  const auto ref = solveWithAlglib(qp, AlglibAlgo::DenseIpm);
  ASSERT_TRUE(ref.success());
  EXPECT_LT((sol.x - ref.x).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(DualActiveSet, DetectsInconsistentEqualities) {
  BandedQp qp({4, 1, 2, 0, 1});
  for (int i = 0; i < 4; ++i) qp.setHessian(i, i, 2.0);
  qp.eqMatrix().row(0) << 1, 2, 3, 4;
  qp.eqMatrix().row(1) << 2, 4, 6, 8;
  qp.eqRhs() << 1.0, 3.0;
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::Infeasible);
  qp.eqRhs() << 1.0, 2.0;  // now redundant but consistent
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::Optimal);
  EXPECT_LT(qp.maxViolation(sol.x), 1e-9);
}

TEST(DualActiveSet, RandomInfeasibleInstances) {
  // A feasible instance plus a row that is the sum of two rows with a bound beyond their sum.
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    BandedQp base = randomQp(rng, 10, 1, 1, 12, 1);
    // Rows 0 and 1 of base with finite upper bounds define the contradiction.
    int r0 = -1, r1 = -1;
    for (int r = 0; r < 12; ++r)
      if (std::isfinite(base.upper(r)) && base.rowNorm(r) > 0) {
        if (r0 < 0)
          r0 = r;
        else if (base.rowCol(r, 0) != base.rowCol(r0, 0)) {
          r1 = r;
          break;
        }
      }
    if (r1 < 0) continue;
    BandedQp qp({10, 1, 1, 13, 2});
    qp.hessianBand() = base.hessianBand();
    qp.gradient() = base.gradient();
    qp.eqMatrix() = base.eqMatrix();
    qp.eqRhs() = base.eqRhs();
    for (int r = 0; r < 12; ++r)
      qp.setRow(r, base.rowCol(r, 0), base.rowVal(r, 0), base.lower(r), base.upper(r));
    qp.setRow(12, base.rowCol(r0, 0), base.rowVal(r0, 0), base.rowCol(r1, 0), base.rowVal(r1, 0),
              base.upper(r0) + base.upper(r1) + 0.3, kInf);
    DualActiveSetSolver solver(qp.dims());
    QpSolution sol(qp.dims());
    EXPECT_EQ(solver.solve(qp, sol), QpStatus::Infeasible) << "trial " << trial;
    EXPECT_TRUE(solveWithAlglib(qp, AlglibAlgo::DenseIpm).infeasible()) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(DualActiveSet, ReportsNonConvexAndInvalidInput) {
  BandedQp qp({2, 0, 0, 0, 1});
  qp.setHessian(0, 0, 1.0);
  qp.setHessian(1, 1, -1.0);
  DualActiveSetSolver solver(qp.dims());
  QpSolution sol(qp.dims());
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::NotConvex);
  qp.setHessian(1, 1, 1.0);
  qp.gradient()(0) = std::nan("");
  EXPECT_EQ(solver.solve(qp, sol), QpStatus::InvalidInput);
  EXPECT_STREQ(toString(QpStatus::Infeasible), "infeasible");
}

TEST(DualActiveSet, NoticesAChangedHessianBetweenSolves) {
  std::mt19937 rng(21);
  BandedQp qp = randomQp(rng, 15, 2, 1, 20, 2);
  DualActiveSetSolver reused(qp.dims());
  QpSolution a(qp.dims()), b(qp.dims());
  ASSERT_EQ(reused.solve(qp, a), QpStatus::Optimal);
  const BandedQp copy = qp;  // same H: same version
  EXPECT_EQ(copy.hessianVersion(), qp.hessianVersion());
  qp.setHessian(3, 3, qp.hessian(3, 3) + 5.0);
  EXPECT_NE(copy.hessianVersion(), qp.hessianVersion());
  ASSERT_EQ(reused.solve(qp, a), QpStatus::Optimal);
  DualActiveSetSolver fresh(qp.dims());
  ASSERT_EQ(fresh.solve(qp, b), QpStatus::Optimal);
  EXPECT_LT((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-12);
  qp.hessianBand()(0, 0) += 1.0;  // write access through the band also counts as a change
  ASSERT_EQ(reused.solve(qp, a), QpStatus::Optimal);
  ASSERT_EQ(fresh.solve(qp, b), QpStatus::Optimal);
  DualActiveSetSolver third(qp.dims());
  QpSolution c(qp.dims());
  ASSERT_EQ(third.solve(qp, c), QpStatus::Optimal);
  EXPECT_LT((a.x - c.x).lpNorm<Eigen::Infinity>(), 1e-12);
}
