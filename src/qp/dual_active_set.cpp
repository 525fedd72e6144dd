#include "wos/qp/dual_active_set.hpp"

#include <algorithm>
#include <cmath>

namespace wos::qp {

namespace {
std::size_t sz(int v) {
  return static_cast<std::size_t>(v);
}
}  // namespace

const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::Optimal:
      return "optimal";
    case QpStatus::Infeasible:
      return "infeasible";
    case QpStatus::MaxIterations:
      return "max_iterations";
    case QpStatus::NotConvex:
      return "not_convex";
    case QpStatus::NumericalError:
      return "numerical_error";
    case QpStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

QpSolution::QpSolution(const QpDims& dims)
    : x(Eigen::VectorXd::Zero(dims.n)),
      yEq(Eigen::VectorXd::Zero(dims.nEq)),
      yIneq(Eigen::VectorXd::Zero(dims.nIneq)),
      active(sz(dims.nIneq), RowState::Inactive) {}

DualActiveSetSolver::DualActiveSetSolver(const QpDims& dims, const QpSettings& settings)
    : dims_(dims),
      settings_(settings),
      chol_(dims.n, dims.bandwidth),
      w_(sz(dims.n)),
      inW_(sz(dims.nIneq), -1),
      lambda_(Eigen::VectorXd::Zero(dims.n)),
      s_(dims.n, dims.n),
      ls_(dims.n, dims.n),
      xu_(dims.n),
      h_(dims.n),
      z_(dims.n),
      w2_(dims.n),
      sv_(dims.n),
      q_(dims.n),
      r_(dims.n),
      tk_(dims.n) {
  if (settings_.maxIterations <= 0) settings_.maxIterations = 5 * (dims.n + dims.nIneq);
  s_.setZero();
  ls_.setZero();
}

double DualActiveSetSolver::dot(const Con& c, const Eigen::VectorXd& v) const {
  if (c.row < 0) {
    const int i = -c.row - 1;
    const int b = qp_->eqBegin(i), e = qp_->eqEnd(i);
    return qp_->eqMatrix().row(i).segment(b, e - b).dot(v.segment(b, e - b));
  }
  return c.sign * qp_->rowDot(c.row, v);
}

double DualActiveSetSolver::rhs(const Con& c) const {
  if (c.row < 0) return qp_->eqRhs()(-c.row - 1);
  return c.sign > 0 ? qp_->upper(c.row) : -qp_->lower(c.row);
}

void DualActiveSetSolver::axpy(const Con& c, double alpha, Eigen::VectorXd& v) const {
  if (c.row < 0) {
    const int i = -c.row - 1;
    const int b = qp_->eqBegin(i), e = qp_->eqEnd(i);
    v.segment(b, e - b) += alpha * qp_->eqMatrix().row(i).segment(b, e - b).transpose();
    return;
  }
  const double a = alpha * c.sign;
  for (int k = 0; k < qp_->rowNnz(c.row); ++k)
    v(qp_->rowCol(c.row, k)) += a * qp_->rowVal(c.row, k);
}

int DualActiveSetSolver::firstCol(const Con& c) const {
  if (c.row < 0) return qp_->eqBegin(-c.row - 1);
  int f = dims_.n;
  for (int k = 0; k < qp_->rowNnz(c.row); ++k) f = std::min(f, qp_->rowCol(c.row, k));
  return f;
}

int DualActiveSetSolver::lastCol(const Con& c) const {
  if (c.row < 0) return std::max(qp_->eqBegin(-c.row - 1), qp_->eqEnd(-c.row - 1) - 1);
  int l = 0;
  for (int k = 0; k < qp_->rowNnz(c.row); ++k) l = std::max(l, qp_->rowCol(c.row, k));
  return l;
}

// For a candidate p: h = H^-1 n_p, s = N h, d = n_p^T h, q = Ls^-1 s, pivot^2 = d - q^T q (the
// Schur complement of adding p, equal to n_p^T z), r = Ls^-T q = S^-1 N H^-1 n_p.
void DualActiveSetSolver::direction(const Con& p) {
  h_.setZero();
  axpy(p, 1.0, h_);
  chol_.solveInPlace(h_, firstCol(p), lastCol(p));
  d_ = dot(p, h_);
  for (int j = 0; j < k_; ++j) sv_(j) = dot(w_[sz(j)], h_);
  double qq = 0.0;
  for (int i = 0; i < k_; ++i) {
    double t = sv_(i);
    const double* li = ls_.row(i).data();
    for (int j = 0; j < i; ++j) t -= li[j] * q_(j);
    q_(i) = t / li[i];
    qq += q_(i) * q_(i);
  }
  pivot2_ = d_ - qq;
  for (int i = k_ - 1; i >= 0; --i) {
    double t = q_(i);
    for (int j = i + 1; j < k_; ++j) t -= ls_(j, i) * r_(j);
    r_(i) = t / ls_(i, i);
  }
}

// The primal step z = H^-1 (n_p - N^T r), after direction(p).
void DualActiveSetSolver::computeStep(const Con& p) {
  z_.setZero();
  axpy(p, 1.0, z_);
  int first = firstCol(p), last = lastCol(p);
  for (int j = 0; j < k_; ++j) {
    if (r_(j) == 0.0) continue;
    axpy(w_[sz(j)], -r_(j), z_);
    first = std::min(first, firstCol(w_[sz(j)]));
    last = std::max(last, lastCol(w_[sz(j)]));
  }
  chol_.solveInPlace(z_, first, last);
}

// Appends p to W using the quantities of the last direction(p).
void DualActiveSetSolver::append(const Con& p, double lambda) {
  const int k = k_;
  for (int j = 0; j < k; ++j) {
    s_(k, j) = sv_(j);
    s_(j, k) = sv_(j);
    ls_(k, j) = q_(j);
  }
  s_(k, k) = d_;
  ls_(k, k) = std::sqrt(pivot2_);
  w_[sz(k)] = p;
  lambda_(k) = lambda;
  if (p.row >= 0) inW_[sz(p.row)] = k;
  ++k_;
}

// Removes W entry `pos`; refactors the trailing part of chol(S). False if it broke down.
bool DualActiveSetSolver::drop(int pos) {
  const Con c = w_[sz(pos)];
  if (c.row >= 0) inW_[sz(c.row)] = -1;
  for (int i = pos; i + 1 < k_; ++i) {
    w_[sz(i)] = w_[sz(i + 1)];
    lambda_(i) = lambda_(i + 1);
    if (w_[sz(i)].row >= 0) inW_[sz(w_[sz(i)].row)] = i;
  }
  // Remove row and column pos of S (symmetric, stored in full).
  for (int i = pos; i + 1 < k_; ++i)
    for (int j = 0; j < k_; ++j) s_(i, j) = s_(i + 1, j);
  for (int j = pos; j + 1 < k_; ++j)
    for (int i = 0; i + 1 < k_; ++i) s_(i, j) = s_(i, j + 1);
  // Rows of L below pos keep their first pos entries (they depend only on S(0..pos-1)).
  for (int i = pos; i + 1 < k_; ++i)
    for (int j = 0; j < pos; ++j) ls_(i, j) = ls_(i + 1, j);
  --k_;
  for (int i = pos; i < k_; ++i) {
    const double* li = ls_.row(i).data();
    for (int j = pos; j <= i; ++j) {
      double t = s_(i, j);
      const double* lj = ls_.row(j).data();
      for (int m = 0; m < j; ++m) t -= li[m] * lj[m];
      if (j == i) {
        if (!(t > 0.0)) return false;
        ls_(i, i) = std::sqrt(t);
      } else {
        ls_(i, j) = t / ls_(j, j);
      }
    }
  }
  return true;
}

// The minimiser over {N x = b} and its multipliers: lambda = S^-1 (N xu - b), x = xu - H^-1 N^T l.
void DualActiveSetSolver::solveEqp(Eigen::VectorXd& x) {
  for (int i = 0; i < k_; ++i) {
    double t = dot(w_[sz(i)], xu_) - rhs(w_[sz(i)]);
    const double* li = ls_.row(i).data();
    for (int j = 0; j < i; ++j) t -= li[j] * tk_(j);
    tk_(i) = t / li[i];
  }
  for (int i = k_ - 1; i >= 0; --i) {
    double t = tk_(i);
    for (int j = i + 1; j < k_; ++j) t -= ls_(j, i) * lambda_(j);
    lambda_(i) = t / ls_(i, i);
  }
  w2_.setZero();
  for (int j = 0; j < k_; ++j) axpy(w_[sz(j)], lambda_(j), w2_);
  chol_.solveInPlace(w2_);
  x = xu_ - w2_;
}

void DualActiveSetSolver::fillSolution(QpSolution& sol, QpStatus status, int iterations) {
  sol.status = status;
  sol.iterations = iterations;
  sol.yEq.setZero();
  sol.yIneq.setZero();
  std::fill(sol.active.begin(), sol.active.end(), RowState::Inactive);
  sol.activeCount = 0;
  for (int j = 0; j < k_; ++j) {
    const Con& c = w_[sz(j)];
    if (c.row < 0) {
      sol.yEq(-c.row - 1) = lambda_(j);
    } else {
      sol.yIneq(c.row) = c.sign * lambda_(j);
      sol.active[sz(c.row)] = c.sign > 0 ? RowState::AtUpper : RowState::AtLower;
      ++sol.activeCount;
    }
  }
  sol.objective = qp_->objective(sol.x);
}

QpStatus DualActiveSetSolver::solve(const BandedQp& qp, QpSolution& sol, bool warmStart) {
  qp_ = &qp;
  k_ = 0;
  std::fill(inW_.begin(), inW_.end(), -1);
  const int n = dims_.n, m = dims_.nIneq;
  const double tol = settings_.feasibilityTolerance;
  const double depTol = settings_.dependenceTolerance;
  Eigen::VectorXd& x = sol.x;

  // NaN or inf anywhere makes the sum non-finite (a cheap, vectorised check).
  if (!std::isfinite(qp.hessianBand().sum() + qp.gradient().sum() + qp.eqMatrix().sum() +
                     qp.eqRhs().sum())) {
    fillSolution(sol, QpStatus::InvalidInput, 0);
    return sol.status;
  }
  for (int r = 0; r < m; ++r) {
    if (std::isnan(qp.lower(r)) || std::isnan(qp.upper(r))) {
      fillSolution(sol, QpStatus::InvalidInput, 0);
      return sol.status;
    }
    // An empty row, or crossed bounds, is infeasible on its own.
    if (qp.lower(r) > qp.upper(r) + tol * std::max(1.0, qp.rowNorm(r)) ||
        (qp.rowNorm(r) == 0.0 && (qp.lower(r) > tol || qp.upper(r) < -tol))) {
      x.setZero();
      fillSolution(sol, QpStatus::Infeasible, 0);
      return sol.status;
    }
  }
  if (factoredVersion_ != qp.hessianVersion() || factoredVersion_ == 0) {
    factoredVersion_ = 0;
    if (!chol_.factor(qp.hessianBand())) {
      x.setZero();
      fillSolution(sol, QpStatus::NotConvex, 0);
      return sol.status;
    }
    factoredVersion_ = qp.hessianVersion();
  }
  xu_ = -qp.gradient();
  chol_.solveInPlace(xu_);

  // Equality rows first (always active, multipliers of any sign); dependent ones are checked for
  // consistency at the end.
  bool dependentEq = false;
  for (int i = 0; i < dims_.nEq; ++i) {
    const Con c{-(i + 1), 1.0};
    direction(c);
    if (pivot2_ <= depTol * d_) {
      dependentEq = true;
      continue;
    }
    append(c, 0.0);
  }
  // Warm start: the guessed rows, skipping dependent ones, then drop negative multipliers.
  if (warmStart) {
    for (int r = 0; r < m && k_ < n; ++r) {
      const RowState st = sol.active[sz(r)];
      if (st == RowState::Inactive || qp.rowNorm(r) == 0.0) continue;
      const Con c{r, st == RowState::AtUpper ? 1.0 : -1.0};
      if (!std::isfinite(rhs(c))) continue;
      direction(c);
      if (pivot2_ <= depTol * d_) continue;
      append(c, 0.0);
    }
  }
  solveEqp(x);
  int iterations = 0;
  bool exact = true;  // x was computed by solveEqp for the current W (no partial steps since)
  for (;;) {
    int worst = -1;
    double worstValue = 0.0;
    for (int j = 0; j < k_; ++j)
      if (!isEq(w_[sz(j)]) && lambda_(j) < worstValue) {
        worstValue = lambda_(j);
        worst = j;
      }
    if (worst < 0) break;
    if (!drop(worst)) {
      fillSolution(sol, QpStatus::NumericalError, iterations);
      return sol.status;
    }
    ++iterations;
    solveEqp(x);
  }

  // Goldfarb-Idnani: add the most violated row, moving primal and dual along the direction that
  // keeps the active rows satisfied and the multipliers feasible, dropping rows whose multiplier
  // reaches zero, until no row is violated.
  int polishes = 0;
  for (;;) {
    Con p;
    double worstViolation = tol;
    bool found = false;
    for (int r = 0; r < m; ++r) {
      if (inW_[sz(r)] >= 0) continue;
      const double nrm = qp.rowNorm(r);
      if (nrm == 0.0) continue;
      const double ax = qp.rowDot(r, x);
      const double vu = (ax - qp.upper(r)) / nrm, vl = (qp.lower(r) - ax) / nrm;
      if (vu > worstViolation) {
        worstViolation = vu;
        p = {r, 1.0};
        found = true;
      } else if (vl > worstViolation) {
        worstViolation = vl;
        p = {r, -1.0};
        found = true;
      }
    }
    if (!found) {
      if (exact) break;
      // Polish: recompute x and the multipliers from the final active set (removes the drift of
      // many partial steps), then re-check.
      solveEqp(x);
      exact = true;
      bool clean = true;
      for (int r = 0; r < m && clean; ++r) {
        if (inW_[sz(r)] >= 0 || qp.rowNorm(r) == 0.0) continue;
        const double ax = qp.rowDot(r, x);
        if ((ax - qp.upper(r)) / qp.rowNorm(r) > tol || (qp.lower(r) - ax) / qp.rowNorm(r) > tol)
          clean = false;
      }
      if (clean || ++polishes > 3) break;
      continue;
    }

    double lambdaP = 0.0;
    exact = false;
    for (;;) {
      if (++iterations > settings_.maxIterations) {
        fillSolution(sol, QpStatus::MaxIterations, iterations);
        return sol.status;
      }
      direction(p);
      double t1 = kInf;
      int blocking = -1;
      for (int j = 0; j < k_; ++j) {
        if (isEq(w_[sz(j)]) || !(r_(j) > 0.0)) continue;
        const double ratio = lambda_(j) / r_(j);
        if (ratio < t1) {
          t1 = ratio;
          blocking = j;
        }
      }
      const bool dependent = pivot2_ <= depTol * d_;
      if (dependent) {
        if (blocking < 0) {
          // n_p = N^T r with r >= 0 on the active inequalities: Farkas certificate of
          // infeasibility.
          fillSolution(sol, QpStatus::Infeasible, iterations);
          return sol.status;
        }
        for (int j = 0; j < k_; ++j) lambda_(j) -= t1 * r_(j);
        lambdaP += t1;
        lambda_(blocking) = 0.0;
        if (!drop(blocking)) {
          fillSolution(sol, QpStatus::NumericalError, iterations);
          return sol.status;
        }
        continue;
      }
      computeStep(p);
      const double violation = dot(p, x) - rhs(p);
      const double t2 = std::max(0.0, violation / pivot2_);
      if (t2 <= t1) {
        x -= t2 * z_;
        for (int j = 0; j < k_; ++j) lambda_(j) -= t2 * r_(j);
        append(p, lambdaP + t2);
        break;
      }
      x -= t1 * z_;
      for (int j = 0; j < k_; ++j) lambda_(j) -= t1 * r_(j);
      lambdaP += t1;
      lambda_(blocking) = 0.0;
      if (!drop(blocking)) {
        fillSolution(sol, QpStatus::NumericalError, iterations);
        return sol.status;
      }
    }
  }

  if (dependentEq) {
    for (int i = 0; i < dims_.nEq; ++i) {
      const int b = qp.eqBegin(i), e = qp.eqEnd(i);
      const double res =
          qp.eqMatrix().row(i).segment(b, e - b).dot(x.segment(b, e - b)) - qp.eqRhs()(i);
      const double nrm = qp.eqMatrix().row(i).norm();
      if (std::abs(res) > tol * std::max(1.0, nrm)) {
        fillSolution(sol, QpStatus::Infeasible, iterations);
        return sol.status;
      }
    }
  }
  fillSolution(sol, QpStatus::Optimal, iterations);
  return sol.status;
}

}  // namespace wos::qp
