#pragma once
/// @file gravity_compensation.hpp
/// Feed-forward joint torques that hold a configuration statically against gravity while the feet
/// in contact carry the weight: tau = G_j(q) - J_c,j(q)^T F, with the contact wrenches F chosen
/// so that the unactuated base is in equilibrium, J_c,b^T F = G_b (single support: unique; double
/// support: the load-weighted least-norm split). MuJoCo's qfrc_bias, computed for a free-floating
/// tree, gives the stance leg almost none of the torque it needs; this does.
/// Allocation-free after construction.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>

#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// Static torques of a configuration with given supporting feet.
class GravityCompensation {
 public:
  /// For the robot of `model` (not owned); allocates a private mjData.
  GravityCompensation(const mjModel* model, const RobotLayout& layout);

  /// Computes the joint torques (jointCount) at configuration q (nq). `leftShare` in [0, 1] is the
  /// fraction of the weight on the left foot (1: left single support, 0: right single support).
  const Eigen::VectorXd& compute(const Eigen::VectorXd& q, double leftShare);

 private:
  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  const mjModel* model_;
  RobotLayout layout_;
  DataPtr data_;
  RowMajor3 jacp_, jacr_;
  Eigen::MatrixXd jc_;       // 12 x nv: left then right foot (linear, angular)
  Eigen::VectorXd gravity_;  // G(q) (nv)
  Eigen::Matrix<double, 6, 6> schur_;
  Eigen::Matrix<double, 12, 1> wrench_;
  Eigen::VectorXd tau_;
};

}  // namespace wos::sim
