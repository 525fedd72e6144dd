#include "wos/sim/mujoco_kinematic_model.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

namespace wos::sim {

int MujocoKinematicModel::nq() const {
  return model_->nq;
}

int MujocoKinematicModel::nv() const {
  return model_->nv;
}

double MujocoKinematicModel::jointLower(int i) const {
  return model_->jnt_range[2 * (i + 1)];
}

double MujocoKinematicModel::jointUpper(int i) const {
  return model_->jnt_range[2 * (i + 1) + 1];
}

MujocoKinematicModel::MujocoKinematicModel(const mjModel* model, const RobotLayout& layout)
    : model_(model),
      layout_(layout),
      data_(makeData(model)),
      jacp_(3, model->nv),
      jacr_(3, model->nv) {
  for (int b = layout_.firstRobotBody; b < model_->nbody; ++b) mass_ += model_->body_mass[b];
  std::copy(model_->qpos0, model_->qpos0 + model_->nq, data_->qpos);
  mj_kinematics(model_, data_.get());
  mj_comPos(model_, data_.get());
}

int MujocoKinematicModel::jointIndex(std::string_view name) const {
  if (name.empty()) return -1;  // (an unnamed joint is "" in the layout: never looked up)
  const auto it = std::find(layout_.jointNames.begin(), layout_.jointNames.end(), name);
  return it == layout_.jointNames.end() ? -1 : static_cast<int>(it - layout_.jointNames.begin());
}

void MujocoKinematicModel::setConfiguration(const Eigen::VectorXd& q) {
  std::copy(q.data(), q.data() + model_->nq, data_->qpos);
  mj_kinematics(model_, data_.get());
  mj_comPos(model_, data_.get());
}

Vec3 MujocoKinematicModel::com() const {
  const mjtNum* c = data_->subtree_com + 3 * layout_.rootBody;
  return {c[0], c[1], c[2]};
}

void MujocoKinematicModel::comJacobian(Eigen::Ref<Eigen::MatrixXd> j) const {
  mj_jacSubtreeCom(model_, data_.get(), jacp_.data(), layout_.rootBody);
  j = jacp_;
}

control::Pose MujocoKinematicModel::framePose(control::Frame f) const {
  const int s = layout_.frameSite[static_cast<std::size_t>(f)];
  control::Pose p;
  p.position =
      Vec3(data_->site_xpos[3 * s], data_->site_xpos[3 * s + 1], data_->site_xpos[3 * s + 2]);
  // site_xmat is row-major 3x3.
  p.rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * s);
  return p;
}

void MujocoKinematicModel::frameJacobian(control::Frame f, Eigen::Ref<Eigen::MatrixXd> j) const {
  const int s = layout_.frameSite[static_cast<std::size_t>(f)];
  mj_jacSite(model_, data_.get(), jacp_.data(), jacr_.data(), s);
  j.topRows(3) = jacp_;
  j.bottomRows(3) = jacr_;
}

void MujocoKinematicModel::integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt,
                                     Eigen::VectorXd& qOut) const {
  qOut = q;
  mj_integratePos(model_, qOut.data(), v.data(), dt);
}

}  // namespace wos::sim
