#pragma once
/// @file dual_active_set.hpp
/// A dual active-set QP solver (Goldfarb and Idnani, Math. Programming 27, 1983) in range-space
/// form, specialised to BandedQp: H = L L^T is factorised once per solve by a banded Cholesky
/// (O(n p^2)); each active-set change costs two banded solves (O(n p)), a few sparse dot products
/// and an O(k^2) update of the Cholesky factor of the k x k Schur complement S = N H^-1 N^T of the
/// active rows N. No n x n matrix is ever formed. The dual method needs no feasible starting point,
/// detects infeasibility exactly (a violated row that is a non-negative combination of active
/// rows), and is warm-started from a guessed active set (in MPC: the previous one, shifted).
/// All memory is allocated at construction; solve() allocates nothing.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "wos/qp/banded_cholesky.hpp"
#include "wos/qp/banded_qp.hpp"

namespace wos::qp {

/// Outcome of a solve.
enum class QpStatus {
  Optimal,         ///< a KKT point (the unique optimum, H being positive definite) was found
  Infeasible,      ///< the constraints admit no point (certified by the dual ray)
  MaxIterations,   ///< the iteration limit was hit first
  NotConvex,       ///< H is not numerically positive definite
  NumericalError,  ///< the active-set factor lost positive definiteness (ill-conditioned data)
  InvalidInput,    ///< NaN in the data
};

/// A short name for a status ("optimal", "infeasible", ...).
const char* toString(QpStatus s);

/// Which side of an inequality row is active.
enum class RowState : std::int8_t {
  Inactive = 0,  ///< neither bound holds with equality (or it was not needed)
  AtLower = -1,  ///< a_r^T x = l_r
  AtUpper = 1,   ///< a_r^T x = u_r
};

/// Tuning of the solver.
struct QpSettings {
  int maxIterations = 0;               ///< active-set changes allowed per solve; 0: 5 (n + nIneq)
  double feasibilityTolerance = 1e-9;  ///< accepted violation of a row, divided by the row's norm
  double dependenceTolerance = 1e-11;  ///< relative Schur pivot below which a row is dependent
};

/// Primal-dual solution; the KKT conditions read H x + g + E^T yEq + A^T yIneq = 0.
struct QpSolution {
  /// Sizes every array for `dims`.
  explicit QpSolution(const QpDims& dims);

  Eigen::VectorXd x;    ///< primal solution (n)
  Eigen::VectorXd yEq;  ///< multipliers of the equality rows (nEq)
  Eigen::VectorXd
      yIneq;  ///< multipliers of the inequality rows: > 0 at upper, < 0 at lower (nIneq)
  std::vector<RowState> active;  ///< the active set (nIneq); read as the warm start of solve()
  QpStatus status = QpStatus::InvalidInput;  ///< outcome of the last solve
  int iterations = 0;      ///< active-set changes (additions and removals) in the last solve
  int activeCount = 0;     ///< number of active inequality rows at the solution
  double objective = 0.0;  ///< 1/2 x^T H x + g^T x at x
};

/// The solver's workspace (hpipm's "ws"), sized once for a QpDims.
class DualActiveSetSolver {
 public:
  /// Allocates the workspace for problems of size `dims`.
  explicit DualActiveSetSolver(const QpDims& dims, const QpSettings& settings = {});

  /// Solves `qp` into `sol`. With warmStart, sol.active is taken as the guessed active set.
  QpStatus solve(const BandedQp& qp, QpSolution& sol, bool warmStart = false);

  /// The settings in use.
  const QpSettings& settings() const { return settings_; }

 private:
  /// An active (or candidate) constraint n^T x <= b: inequality row `row` with side `sign`
  /// (+1 upper, -1 lower, n = sign a_r), or equality row -(row + 1) (n = E_i, sign +1).
  struct Con {
    int row = 0;        ///< row code
    double sign = 1.0;  ///< side
  };

  double dot(const Con& c, const Eigen::VectorXd& v) const;
  double rhs(const Con& c) const;
  void axpy(const Con& c, double alpha, Eigen::VectorXd& v) const;
  int firstCol(const Con& c) const;
  int lastCol(const Con& c) const;
  bool isEq(const Con& c) const { return c.row < 0; }

  void direction(const Con& p);
  void append(const Con& p, double lambda);
  bool drop(int pos);
  void solveEqp(Eigen::VectorXd& x);
  void computeStep(const Con& p);
  void fillSolution(QpSolution& sol, QpStatus status, int iterations);

  QpDims dims_;
  QpSettings settings_;
  const BandedQp* qp_ = nullptr;
  BandedCholesky chol_;
  std::uint64_t factoredVersion_ = 0;  ///< hessianVersion() of the H in chol_, 0 if none
  int k_ = 0;                          ///< active constraints
  std::vector<Con> w_;                 ///< the active set W (kmax)
  std::vector<int> inW_;               ///< position of each inequality row in W, or -1 (nIneq)
  Eigen::VectorXd lambda_;             ///< multipliers of W (kmax), >= 0 for inequalities
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> s_;   ///< S (kmax^2)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> ls_;  ///< chol(S)
  Eigen::VectorXd xu_;               ///< unconstrained minimiser -H^-1 g (n)
  Eigen::VectorXd h_, z_, w2_;       ///< H^-1 n_p, primal step, scratch (n)
  Eigen::VectorXd sv_, q_, r_, tk_;  ///< N h, Ls^-1 s, S^-1 N h, scratch (kmax)
  double d_ = 0.0, pivot2_ = 0.0;    ///< n_p^T H^-1 n_p and the Schur pivot n_p^T z
};

}  // namespace wos::qp
