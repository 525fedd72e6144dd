#pragma once
/// @file mujoco_kinematic_model.hpp
/// control::KinematicModel on MuJoCo: its own mjData (separate from the simulated state), forward
/// kinematics by mj_kinematics + mj_comPos, the CoM Jacobian by mj_jacSubtreeCom, frame Jacobians
/// by mj_jacSite. Allocation-free after construction.

#include <Eigen/Core>

#include "wos/control/kinematic_model.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::sim {

/// Kinematics of the robot of a compiled model (the model must outlive this object).
class MujocoKinematicModel final : public control::KinematicModel {
 public:
  /// Uses `model` (not owned) and the layout of its robot; allocates a private mjData.
  MujocoKinematicModel(const mjModel* model, const RobotLayout& layout);

  int nq() const override;
  int nv() const override;
  int jointIndex(std::string_view name) const override;
  double jointLower(int i) const override;
  double jointUpper(int i) const override;
  double totalMass() const override { return mass_; }

  void setConfiguration(const Eigen::VectorXd& q) override;
  Vec3 com() const override;
  void comJacobian(Eigen::Ref<Eigen::MatrixXd> j) const override;
  control::Pose framePose(control::Frame f) const override;
  void frameJacobian(control::Frame f, Eigen::Ref<Eigen::MatrixXd> j) const override;
  void integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt,
                 Eigen::VectorXd& qOut) const override;

 private:
  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  const mjModel* model_;
  RobotLayout layout_;
  DataPtr data_;
  double mass_ = 0.0;
  mutable RowMajor3 jacp_, jacr_;
};

}  // namespace wos::sim
