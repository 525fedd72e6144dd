#pragma once
/// @file centroidal_momentum.hpp
/// The robot's centroidal angular momentum L (about its centre of mass) at a configuration and
/// velocity, on MuJoCo (mj_subtreeVel), with its own mjData. Used to predict the multi-body ZMP
/// of a planned whole-body motion (pipeline/zmp_compensation.hpp). Allocation-free after
/// construction.

#include <Eigen/Core>

#include "wos/core/types.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// Centroidal angular momentum of the robot of a compiled model (the model must outlive this).
class CentroidalMomentum {
 public:
  /// Uses `model` (not owned) and its robot `layout`; allocates a private mjData.
  CentroidalMomentum(const mjModel* model, const RobotLayout& layout);

  /// Sets q (nq) and v (nv, MuJoCo's free-joint convention) and computes the centre of mass and
  /// the angular momentum about it.
  void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Centre of mass p_c at the last compute() [m].
  Vec3 com() const;
  /// Angular momentum L about p_c at the last compute() [kg m^2/s].
  Vec3 angularMomentum() const;

 private:
  const mjModel* model_;
  int rootBody_ = 0;
  DataPtr data_;
};

}  // namespace wos::sim
