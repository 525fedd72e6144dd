#pragma once
/// @file banded_cholesky.hpp
/// Cholesky factorisation H = L L^T of a symmetric positive-definite banded matrix, in LAPACK-like
/// lower band storage, with forward/backward solves. Memory is sized once; factor() and the solves
/// allocate nothing. Cost: factor O(n p^2), solve O(n p) for n unknowns and half-bandwidth p.

#include <Eigen/Core>
#include <vector>

namespace wos::qp {

/// A banded Cholesky factor of fixed size (n, p).
class BandedCholesky {
 public:
  /// Sizes the factor for an n x n matrix with half-bandwidth p (H(i,j) = 0 for |i - j| > p).
  BandedCholesky(int n, int p);

  /// Factorises the matrix whose lower band is `band`, band(d, j) = H(j + d, j), d = 0..p.
  /// Returns false (and leaves the factor unusable) if H is not numerically positive definite.
  bool factor(const Eigen::MatrixXd& band);

  /// Solves L y = v in place over rows [first, end); v is zero outside [first, end).
  void forwardInPlace(Eigen::VectorXd& v, int first, int end) const;
  /// Solves L^T x = y in place over rows [begin, end); y is zero outside [begin, end).
  void backwardInPlace(Eigen::VectorXd& v, int begin, int end) const;
  /// Solves H x = v in place. v is known to be zero outside [first, last] (a speed hint): only
  /// the diagonal blocks of H that this range touches are solved (H may decouple into independent
  /// blocks, found by factor()); the rest of v stays zero.
  void solveInPlace(Eigen::VectorXd& v, int first = 0, int last = -1) const;
  /// First column of the independent diagonal block that holds column j.
  int blockBegin(int j) const { return blockBegin_[static_cast<std::size_t>(j)]; }
  /// One past the last column of the independent diagonal block that holds column j.
  int blockEnd(int j) const { return blockEnd_[static_cast<std::size_t>(j)]; }

  /// Number of unknowns n.
  int size() const { return n_; }
  /// Half-bandwidth p.
  int bandwidth() const { return p_; }

 private:
  int n_, p_;
  Eigen::MatrixXd l_;        ///< (p+1) x n: l_(d, j) = L(j + d, j); the diagonal is stored as given
  Eigen::VectorXd invDiag_;  ///< n: 1 / L(j, j)
  std::vector<int> blockBegin_, blockEnd_;  ///< n each: the decoupled block of each column
};

}  // namespace wos::qp
