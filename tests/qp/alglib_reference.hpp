#pragma once
/// @file alglib_reference.hpp
/// An independent reference solver for tests: ALGLIB's minqp (Debian libalglib-dev) run on the
/// dense form of a BandedQp.

#include <Eigen/Core>
#include <string>

#include "wos/qp/banded_qp.hpp"

namespace wos::qp::test {

/// Which ALGLIB QP algorithm to use.
enum class AlglibAlgo { DenseIpm, Bleic, DenseAul };

/// ALGLIB's answer.
struct AlglibResult {
  Eigen::VectorXd x;        ///< its solution
  int terminationType = 0;  ///< ALGLIB's code: > 0 success, -3 / -2 infeasible
  bool success() const { return terminationType > 0; }
  bool infeasible() const { return terminationType == -3 || terminationType == -2; }
};

/// Solves `qp` with ALGLIB.
AlglibResult solveWithAlglib(const BandedQp& qp, AlglibAlgo algo);

}  // namespace wos::qp::test
