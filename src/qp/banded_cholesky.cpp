#include "wos/qp/banded_cholesky.hpp"

#include <algorithm>
#include <cmath>

namespace wos::qp {

BandedCholesky::BandedCholesky(int n, int p)
    : n_(n),
      p_(p),
      l_(p + 1, n),
      invDiag_(n),
      blockBegin_(static_cast<std::size_t>(n), 0),
      blockEnd_(static_cast<std::size_t>(n), n) {
  l_.setZero();
  invDiag_.setZero();
}

bool BandedCholesky::factor(const Eigen::MatrixXd& band) {
  // Column-oriented banded Cholesky: L(i, j) = (H(i, j) - sum_k L(i, k) L(j, k)) / L(j, j).
  for (int j = 0; j < n_; ++j) {
    const int k0 = std::max(0, j - p_);
    double d = band(0, j);
    for (int k = k0; k < j; ++k) {
      const double ljk = l_(j - k, k);
      d -= ljk * ljk;
    }
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    l_(0, j) = ljj;
    invDiag_(j) = 1.0 / ljj;
    const int iEnd = std::min(n_ - 1, j + p_);
    for (int i = j + 1; i <= iEnd; ++i) {
      double s = band(i - j, j);
      for (int k = std::max(0, i - p_); k < j; ++k) s -= l_(i - k, k) * l_(j - k, k);
      l_(i - j, j) = s * invDiag_(j);
    }
  }
  // Independent diagonal blocks: a boundary before column j if no band entry couples a column
  // < j with a column >= j (then L is block diagonal too).
  int begin = 0;
  for (int j = 1; j <= n_; ++j) {
    bool boundary = j == n_;
    if (!boundary) {
      boundary = true;
      for (int i = std::max(0, j - p_); i < j && boundary; ++i)
        for (int d = j - i; d <= p_ && boundary; ++d)
          if (band(d, i) != 0.0) boundary = false;
    }
    if (boundary) {
      for (int c = begin; c < j; ++c) {
        blockBegin_[static_cast<std::size_t>(c)] = begin;
        blockEnd_[static_cast<std::size_t>(c)] = j;
      }
      begin = j;
    }
  }
  return true;
}

void BandedCholesky::solveInPlace(Eigen::VectorXd& v, int first, int last) const {
  if (last < 0) last = n_ - 1;
  const int end = blockEnd(last);
  forwardInPlace(v, first, end);
  backwardInPlace(v, blockBegin(first), end);
}

void BandedCholesky::forwardInPlace(Eigen::VectorXd& v, int first, int end) const {
  for (int i = first; i < end; ++i) {
    double s = v(i);
    for (int k = std::max(first, i - p_); k < i; ++k) s -= l_(i - k, k) * v(k);
    v(i) = s * invDiag_(i);
  }
}

void BandedCholesky::backwardInPlace(Eigen::VectorXd& v, int begin, int end) const {
  for (int i = end - 1; i >= begin; --i) {
    double s = v(i);
    const int kEnd = std::min(end - 1, i + p_);
    for (int k = i + 1; k <= kEnd; ++k) s -= l_(k - i, i) * v(k);
    v(i) = s * invDiag_(i);
  }
}

}  // namespace wos::qp
