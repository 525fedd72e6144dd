#include "alglib_reference.hpp"

#include <optimization.h>

#include <cmath>

namespace wos::qp::test {

AlglibResult solveWithAlglib(const BandedQp& qp, AlglibAlgo algo) {
  const QpDims& d = qp.dims();
  const int n = d.n;
  alglib::real_2d_array a;
  a.setlength(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a[i][j] = qp.hessian(i, j);
  alglib::real_1d_array b;
  b.setlength(n);
  for (int i = 0; i < n; ++i) b[i] = qp.gradient()(i);

  const int rows = d.nEq + d.nIneq;
  alglib::real_2d_array c;
  alglib::real_1d_array al, au;
  c.setlength(rows > 0 ? rows : 1, n);
  al.setlength(rows > 0 ? rows : 1);
  au.setlength(rows > 0 ? rows : 1);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < n; ++j) c[i][j] = 0.0;
  for (int i = 0; i < d.nEq; ++i) {
    for (int j = 0; j < n; ++j) c[i][j] = qp.eqMatrix()(i, j);
    al[i] = au[i] = qp.eqRhs()(i);
  }
  for (int r = 0; r < d.nIneq; ++r) {
    const int i = d.nEq + r;
    for (int k = 0; k < qp.rowNnz(r); ++k) c[i][qp.rowCol(r, k)] += qp.rowVal(r, k);
    al[i] = std::isfinite(qp.lower(r)) ? qp.lower(r) : alglib::fp_neginf;
    au[i] = std::isfinite(qp.upper(r)) ? qp.upper(r) : alglib::fp_posinf;
  }

  alglib::minqpstate state;
  alglib::minqpreport rep;
  alglib::minqpcreate(n, state);
  alglib::minqpsetquadraticterm(state, a);
  alglib::minqpsetlinearterm(state, b);
  if (rows > 0) alglib::minqpsetlc2dense(state, c, al, au, rows);
  alglib::minqpsetscaleautodiag(state);
  switch (algo) {
    case AlglibAlgo::DenseIpm:
      alglib::minqpsetalgodenseipm(state, 1e-12);
      break;
    case AlglibAlgo::Bleic:
      alglib::minqpsetalgobleic(state, 0.0, 0.0, 1e-13, 0);
      break;
    case AlglibAlgo::DenseAul:
      alglib::minqpsetalgodenseaul(state, 1e-12, 1e4, 10);
      break;
  }
  alglib::minqpoptimize(state);
  alglib::real_1d_array x;
  alglib::minqpresults(state, x, rep);
  AlglibResult out;
  out.terminationType = static_cast<int>(rep.terminationtype);
  out.x.resize(n);
  for (int i = 0; i < n; ++i) out.x(i) = x[i];
  return out;
}

}  // namespace wos::qp::test
