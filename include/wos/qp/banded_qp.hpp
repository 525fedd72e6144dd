#pragma once
/// @file banded_qp.hpp
/// Dimensions and data of a structured convex QP (hpipm's "dim" and "qp"):
///
///   minimise    1/2 x^T H x + g^T x
///   subject to  E x = e                      (nEq dense equality rows)
///               l_r <= a_r^T x <= u_r        (nIneq sparse two-sided rows, r = 0..nIneq-1)
///
/// with H symmetric positive definite and banded (H(i, j) = 0 for |i - j| > p). A simple bound on
/// one variable is a row with one nonzero; l_r = -inf or u_r = +inf makes a row one-sided. The
/// storage is sized once by QpDims; filling the data allocates nothing.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace wos::qp {

/// +infinity, for an absent bound.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Sizes of a banded QP, fixed at construction.
struct QpDims {
  int n = 0;          ///< number of variables
  int bandwidth = 0;  ///< half-bandwidth p of H
  int nEq = 0;        ///< number of dense equality rows
  int nIneq = 0;      ///< number of sparse two-sided inequality rows
  int maxRowNnz = 1;  ///< the largest number of nonzeros of one inequality row
};

/// The data of one QP instance.
class BandedQp {
 public:
  /// Allocates storage for `dims`; H = 0, g = 0, no equality row, every inequality row empty
  /// and unbounded.
  explicit BandedQp(const QpDims& dims);

  /// The sizes.
  const QpDims& dims() const { return dims_; }

  /// Lower band of H, (p+1) x n: hessianBand()(d, j) = H(j + d, j). Write access marks H as
  /// changed (see hessianVersion()).
  Eigen::MatrixXd& hessianBand() {
    touchHessian();
    return hBand_;
  }
  /// Lower band of H (read only).
  const Eigen::MatrixXd& hessianBand() const { return hBand_; }
  /// Sets H(i, j) = H(j, i) = v; requires |i - j| <= p.
  void setHessian(int i, int j, double v);
  /// H(i, j) (zero outside the band).
  double hessian(int i, int j) const;
  /// A number that changes whenever H may have changed; copies of a QP share it while their H
  /// is the same. Solvers use it to keep the factorisation of an unchanged H.
  std::uint64_t hessianVersion() const { return hVersion_; }
  /// y = H x, for n-vectors.
  void multiplyHessian(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

  /// Linear term g (n).
  Eigen::VectorXd& gradient() { return g_; }
  /// Linear term g (read only).
  const Eigen::VectorXd& gradient() const { return g_; }

  /// Equality matrix E (nEq x n, dense).
  Eigen::MatrixXd& eqMatrix() { return e_; }
  /// Equality matrix E (read only).
  const Eigen::MatrixXd& eqMatrix() const { return e_; }
  /// Equality right-hand side e (nEq).
  Eigen::VectorXd& eqRhs() { return eRhs_; }
  /// Equality right-hand side e (read only).
  const Eigen::VectorXd& eqRhs() const { return eRhs_; }
  /// Declares that row i of E is zero outside columns [begin, end) (a speed hint; default: all).
  void setEqSupport(int i, int begin, int end);
  /// First column of the declared support of equality row i.
  int eqBegin(int i) const { return eqBegin_[static_cast<std::size_t>(i)]; }
  /// One past the last column of the declared support of equality row i.
  int eqEnd(int i) const { return eqEnd_[static_cast<std::size_t>(i)]; }

  /// Sets inequality row r: nonzeros vals at columns cols (at most maxRowNnz), bounds [lower,
  /// upper].
  void setRow(int r, std::span<const int> cols, std::span<const double> vals, double lower,
              double upper);
  /// Sets inequality row r to the single nonzero v at column c, with bounds [lower, upper].
  void setRow(int r, int c, double v, double lower, double upper);
  /// Sets inequality row r to the nonzeros v0 at c0 and v1 at c1, with bounds [lower, upper].
  void setRow(int r, int c0, double v0, int c1, double v1, double lower, double upper);
  /// Changes only the bounds of row r.
  void setRowBounds(int r, double lower, double upper) {
    lower_[static_cast<std::size_t>(r)] = lower;
    upper_[static_cast<std::size_t>(r)] = upper;
  }

  /// Number of nonzeros of row r.
  int rowNnz(int r) const { return nnz_[static_cast<std::size_t>(r)]; }
  /// Column of the k-th nonzero of row r.
  int rowCol(int r, int k) const { return cols_[slot(r, k)]; }
  /// Value of the k-th nonzero of row r.
  double rowVal(int r, int k) const { return vals_[slot(r, k)]; }
  /// Euclidean norm of row r.
  double rowNorm(int r) const { return norm_[static_cast<std::size_t>(r)]; }
  /// Lower bound l_r (may be -inf).
  double lower(int r) const { return lower_[static_cast<std::size_t>(r)]; }
  /// Upper bound u_r (may be +inf).
  double upper(int r) const { return upper_[static_cast<std::size_t>(r)]; }
  /// a_r^T x.
  double rowDot(int r, const Eigen::VectorXd& x) const {
    double s = 0.0;
    const std::size_t base = slot(r, 0);
    for (int k = 0; k < nnz_[static_cast<std::size_t>(r)]; ++k)
      s += vals_[base + static_cast<std::size_t>(k)] * x(cols_[base + static_cast<std::size_t>(k)]);
    return s;
  }

  /// 1/2 x^T H x + g^T x.
  double objective(const Eigen::VectorXd& x) const;
  /// The largest violation of any constraint at x (equalities and inequalities, absolute) [same
  /// units as the rows].
  double maxViolation(const Eigen::VectorXd& x) const;

 private:
  std::size_t slot(int r, int k) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(dims_.maxRowNnz) +
           static_cast<std::size_t>(k);
  }
  void finishRow(int r, int nnz, double lower, double upper);
  void touchHessian();

  QpDims dims_;
  Eigen::MatrixXd hBand_;                     ///< (p+1) x n
  std::uint64_t hVersion_ = 0;                ///< see hessianVersion()
  Eigen::VectorXd g_;                         ///< n
  Eigen::MatrixXd e_;                         ///< nEq x n
  Eigen::VectorXd eRhs_;                      ///< nEq
  std::vector<int> eqBegin_, eqEnd_;          ///< nEq each
  std::vector<int> cols_;                     ///< nIneq * maxRowNnz
  std::vector<double> vals_;                  ///< nIneq * maxRowNnz
  std::vector<int> nnz_;                      ///< nIneq
  std::vector<double> norm_, lower_, upper_;  ///< nIneq each
};

}  // namespace wos::qp
