#include "wos/sim/gravity_compensation.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>

namespace wos::sim {

GravityCompensation::GravityCompensation(const mjModel* model, const RobotLayout& layout)
    : model_(model),
      layout_(layout),
      data_(makeData(model)),
      jacp_(3, model->nv),
      jacr_(3, model->nv),
      jc_(12, model->nv),
      gravity_(model->nv),
      tau_(layout.jointCount) {}

const Eigen::VectorXd& GravityCompensation::compute(const Eigen::VectorXd& q, double leftShare) {
  const mjModel* m = model_;
  mjData* d = data_.get();
  std::copy(q.data(), q.data() + m->nq, d->qpos);
  std::fill(d->qvel, d->qvel + m->nv, 0.0);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, gravity_.data());  // zero velocity, zero acceleration: gravity only
  // Contact Jacobians at the sole centres (the wrench is applied there).
  for (int i = 0; i < 2; ++i) {
    const int site = layout_.frameSite[static_cast<std::size_t>(
        i == 0 ? control::Frame::LeftSole : control::Frame::RightSole)];
    mj_jacSite(m, d, jacp_.data(), jacr_.data(), site);
    jc_.block(6 * i, 0, 3, m->nv) = jacp_;
    jc_.block(6 * i + 3, 0, 3, m->nv) = jacr_;
  }
  // Base equilibrium A F = G_b with A = J_c,b^T (6 x 12); weighted least norm with weights
  // s_i = share of foot i: F = S A^T (A S A^T)^-1 G_b (a foot with no share takes no wrench).
  const double share[2] = {std::clamp(leftShare, 0.0, 1.0), 1.0 - std::clamp(leftShare, 0.0, 1.0)};
  schur_.setZero();
  for (int i = 0; i < 2; ++i) {
    const auto a = jc_.block<6, 6>(6 * i, 0);  // rows of foot i, base columns
    schur_.noalias() += share[i] * a.transpose() * a;
  }
  const Eigen::Matrix<double, 6, 1> gb = gravity_.head<6>();
  const Eigen::Matrix<double, 6, 1> y = schur_.ldlt().solve(gb);
  for (int i = 0; i < 2; ++i) {
    wrench_.segment<6>(6 * i).noalias() = share[i] * jc_.block<6, 6>(6 * i, 0) * y;
  }
  tau_.noalias() = gravity_.tail(layout_.jointCount);
  tau_.noalias() -= jc_.rightCols(layout_.jointCount).transpose() * wrench_;
  return tau_;
}

}  // namespace wos::sim
