#include "wos/qp/banded_qp.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace wos::qp {

namespace {
std::size_t sz(int v) {
  return static_cast<std::size_t>(v);
}
std::atomic<std::uint64_t> gHessianVersions{0};
}  // namespace

void BandedQp::touchHessian() {
  hVersion_ = 1 + gHessianVersions.fetch_add(1);
}

BandedQp::BandedQp(const QpDims& dims)
    : dims_(dims),
      hBand_(dims.bandwidth + 1, dims.n),
      g_(dims.n),
      e_(dims.nEq, dims.n),
      eRhs_(dims.nEq),
      eqBegin_(sz(dims.nEq), 0),
      eqEnd_(sz(dims.nEq), dims.n),
      cols_(sz(dims.nIneq) * sz(dims.maxRowNnz), 0),
      vals_(sz(dims.nIneq) * sz(dims.maxRowNnz), 0.0),
      nnz_(sz(dims.nIneq), 0),
      norm_(sz(dims.nIneq), 0.0),
      lower_(sz(dims.nIneq), -kInf),
      upper_(sz(dims.nIneq), kInf) {
  if (dims.n <= 0 || dims.bandwidth < 0 || dims.nEq < 0 || dims.nIneq < 0 || dims.maxRowNnz < 1 ||
      dims.nEq > dims.n)
    throw std::invalid_argument("BandedQp: invalid dimensions");
  hBand_.setZero();
  touchHessian();
  g_.setZero();
  e_.setZero();
  eRhs_.setZero();
}

void BandedQp::setHessian(int i, int j, double v) {
  touchHessian();
  if (i < j) std::swap(i, j);
  hBand_(i - j, j) = v;
}

double BandedQp::hessian(int i, int j) const {
  if (i < j) std::swap(i, j);
  return i - j <= dims_.bandwidth ? hBand_(i - j, j) : 0.0;
}

void BandedQp::multiplyHessian(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  const int n = dims_.n, p = dims_.bandwidth;
  for (int i = 0; i < n; ++i) y(i) = hBand_(0, i) * x(i);
  for (int j = 0; j < n; ++j)
    for (int d = 1; d <= p && j + d < n; ++d) {
      const double h = hBand_(d, j);
      y(j + d) += h * x(j);
      y(j) += h * x(j + d);
    }
}

void BandedQp::setEqSupport(int i, int begin, int end) {
  eqBegin_[sz(i)] = std::clamp(begin, 0, dims_.n);
  eqEnd_[sz(i)] = std::clamp(end, eqBegin_[sz(i)], dims_.n);
}

void BandedQp::setRow(int r, std::span<const int> cols, std::span<const double> vals, double lower,
                      double upper) {
  const int nnz = static_cast<int>(std::min(cols.size(), vals.size()));
  if (nnz > dims_.maxRowNnz) throw std::invalid_argument("BandedQp::setRow: too many nonzeros");
  for (int k = 0; k < nnz; ++k) {
    cols_[slot(r, k)] = cols[sz(k)];
    vals_[slot(r, k)] = vals[sz(k)];
  }
  finishRow(r, nnz, lower, upper);
}

void BandedQp::setRow(int r, int c, double v, double lower, double upper) {
  cols_[slot(r, 0)] = c;
  vals_[slot(r, 0)] = v;
  finishRow(r, 1, lower, upper);
}

void BandedQp::setRow(int r, int c0, double v0, int c1, double v1, double lower, double upper) {
  if (dims_.maxRowNnz < 2) throw std::invalid_argument("BandedQp::setRow: too many nonzeros");
  cols_[slot(r, 0)] = c0;
  vals_[slot(r, 0)] = v0;
  cols_[slot(r, 1)] = c1;
  vals_[slot(r, 1)] = v1;
  finishRow(r, 2, lower, upper);
}

void BandedQp::finishRow(int r, int nnz, double lower, double upper) {
  double s = 0.0;
  for (int k = 0; k < nnz; ++k) s += vals_[slot(r, k)] * vals_[slot(r, k)];
  nnz_[sz(r)] = nnz;
  norm_[sz(r)] = std::sqrt(s);
  lower_[sz(r)] = lower;
  upper_[sz(r)] = upper;
}

double BandedQp::objective(const Eigen::VectorXd& x) const {
  double f = 0.0;
  const int n = dims_.n, p = dims_.bandwidth;
  for (int j = 0; j < n; ++j) {
    f += 0.5 * hBand_(0, j) * x(j) * x(j) + g_(j) * x(j);
    for (int d = 1; d <= p && j + d < n; ++d) f += hBand_(d, j) * x(j) * x(j + d);
  }
  return f;
}

double BandedQp::maxViolation(const Eigen::VectorXd& x) const {
  double v = 0.0;
  for (int i = 0; i < dims_.nEq; ++i) v = std::max(v, std::abs(e_.row(i).dot(x) - eRhs_(i)));
  for (int r = 0; r < dims_.nIneq; ++r) {
    const double ax = rowDot(r, x);
    v = std::max({v, ax - upper(r), lower(r) - ax});
  }
  return v;
}

}  // namespace wos::qp
