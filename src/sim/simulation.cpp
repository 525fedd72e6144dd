#include "wos/sim/simulation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wos/sim/scene.hpp"

namespace wos::sim {

namespace {

int requireId(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("robot model lacks '") + name + "'");
  return id;
}

bool isLegJoint(const std::string& name) {
  return name.find("HIP") != std::string::npos || name.find("KNEE") != std::string::npos ||
         name.find("ANKLE") != std::string::npos;
}

}  // namespace

RobotLayout::RobotLayout(const mjModel* m) {
  rootBody = requireId(m, mjOBJ_BODY, "body");
  firstRobotBody = rootBody;
  const int root = requireId(m, mjOBJ_JOINT, "root");
  if (m->jnt_type[root] != mjJNT_FREE || m->jnt_qposadr[root] != 0 || m->jnt_dofadr[root] != 0) {
    throw std::runtime_error("robot model: 'root' must be the first joint and free");
  }
  jointCount = m->njnt - 1;
  for (int j = 1; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE || m->jnt_qposadr[j] != 6 + j || m->jnt_dofadr[j] != 5 + j) {
      throw std::runtime_error("robot model: every joint after 'root' must be a hinge, in order");
    }
    jointNames.emplace_back(mj_id2name(m, mjOBJ_JOINT, j));
  }
  actuatorJoint.resize(static_cast<std::size_t>(m->nu));
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) throw std::runtime_error("actuator not on a joint");
    actuatorJoint[static_cast<std::size_t>(a)] = m->actuator_trnid[2 * a] - 1;
  }
  frameSite[static_cast<int>(control::Frame::LeftSole)] = requireId(m, mjOBJ_SITE, "l_sole_center");
  frameSite[static_cast<int>(control::Frame::RightSole)] =
      requireId(m, mjOBJ_SITE, "r_sole_center");
  frameSite[static_cast<int>(control::Frame::Pelvis)] = requireId(m, mjOBJ_SITE, "pelvis");
  frameSite[static_cast<int>(control::Frame::Torso)] = requireId(m, mjOBJ_SITE, "torso");
  frameSite[static_cast<int>(control::Frame::Head)] = requireId(m, mjOBJ_SITE, "head_camera");
  footGeom[0] = requireId(m, mjOBJ_GEOM, "l_foot");
  footGeom[1] = requireId(m, mjOBJ_GEOM, "r_foot");
}

ServoGains ServoGains::defaults(const RobotLayout& layout) {
  ServoGains g;
  g.kp.resize(layout.jointCount);
  g.kd.resize(layout.jointCount);
  for (int i = 0; i < layout.jointCount; ++i) {
    const std::string& n = layout.jointNames[static_cast<std::size_t>(i)];
    if (isLegJoint(n)) {
      g.kp(i) = 3000.0;
      g.kd(i) = 150.0;
    } else if (n.find("CHEST") != std::string::npos) {
      g.kp(i) = 1500.0;
      g.kd(i) = 60.0;
    } else {
      g.kp(i) = 300.0;
      g.kd(i) = 10.0;
    }
  }
  return g;
}

Simulation::Simulation(const Scenario& scenario, const std::string& robotXml,
                       const SimulationOptions& options)
    : xml_(sceneXml(scenario, robotXml, options.scene)),
      model_(loadModelFromXml(xml_, "scene.xml")),
      data_(makeData(model_.get())),
      layout_(model_.get()),
      options_(options) {
  model_->opt.timestep = options.timestep;
  // The motors' torque limits (HRP-4's, the actuators' ctrlrange) are enforced by the servo law
  // itself (servoStep), so MuJoCo must not clamp the actuator input.
  torqueLimit_ = Eigen::VectorXd::Zero(layout_.jointCount);
  motorTorque_ = Eigen::VectorXd::Zero(layout_.jointCount);
  for (int a = 0; a < model_->nu; ++a) {
    const double lo = model_->actuator_ctrlrange[2 * a], hi = model_->actuator_ctrlrange[2 * a + 1];
    if (!(model_->actuator_ctrllimited[a] != 0 && lo < 0.0 && hi > 0.0)) {
      throw std::runtime_error("robot model: every actuator needs a symmetric ctrlrange");
    }
    torqueLimit_(layout_.actuatorJoint[static_cast<std::size_t>(a)]) = std::min(-lo, hi);
    model_->actuator_ctrllimited[a] = 0;
  }
  setServoGains(ServoGains::defaults(layout_));
  for (int b = layout_.firstRobotBody; b < model_->nbody; ++b) weight_ += model_->body_mass[b];
  weight_ *= -model_->opt.gravity[2];
  // Moving obstacles: their mocap bodies (sceneXml), placed by updateMovingObstacles.
  movingObstacles_ = scenario.movingObstacles;
  hiddenZ_ = hiddenObstacleZ(scenario, options.scene);
  const double bottom = sceneBottom(scenario, options.scene);
  for (std::size_t i = 0; i < movingObstacles_.size(); ++i) {
    movingObstacles_[i].patch.name.clear();
    const std::string name = movingObstacleBodyName(i);
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
    if (body < 0 || model_->body_mocapid[body] < 0 || body >= layout_.firstRobotBody) {
      throw std::runtime_error("scene: moving obstacle body '" + name + "' missing or not mocap");
    }
    obstacleBody_.push_back(body);
    obstacleHalfHeight_.push_back(
        std::max(0.5 * (movingObstacles_[i].patch.height - bottom), 1e-3));
  }
  updateMovingObstacles(0.0);
  mj_forward(model_.get(), data_.get());
}

void Simulation::setServoGains(const ServoGains& gains) {
  gains_ = gains;
  for (int j = 0; j < layout_.jointCount; ++j) model_->dof_damping[6 + j] = gains.kd(j);
}

void Simulation::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  std::copy(q.data(), q.data() + m->nq, d->qpos);
  std::copy(v.data(), v.data() + m->nv, d->qvel);
  std::fill(d->ctrl, d->ctrl + m->nu, 0.0);
  std::fill(d->qacc_warmstart, d->qacc_warmstart + m->nv, 0.0);
  mj_forward(m, d);
}

void Simulation::getState(Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const mjModel* m = model_.get();
  q = Eigen::Map<const Eigen::VectorXd>(data_->qpos, m->nq);
  v = Eigen::Map<const Eigen::VectorXd>(data_->qvel, m->nv);
}

void Simulation::stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand) {
  servoStep(qCommand, qdCommand, nullptr);
}

void Simulation::stepServo(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand,
                           const Eigen::VectorXd& tauFeedforward) {
  servoStep(qCommand, qdCommand, &tauFeedforward);
}

void Simulation::servoStep(const Eigen::VectorXd& qCommand, const Eigen::VectorXd& qdCommand,
                           const Eigen::VectorXd* tauFeedforward) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // mj_step1 computes the position and velocity stages (qfrc_bias among them) of this state.
  mj_step1(m, d);
  for (int a = 0; a < m->nu; ++a) {
    const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
    // The servo's torque: tau = kp (q^r - q) + kd (qdot^r - qdot) + tau_ff, clamped to the
    // motor's limit. Its -kd qdot part is realised by the joint's implicit damping
    // (dof_damping = kd, evaluated by MuJoCo at the next velocity), so the actuator is sent
    // tau + kd qdot: the joint then receives tau + kd (qdot - qdot_next), i.e. tau with the
    // damping made implicit. (Clamping the actuator input alone would cap the joint speed at
    // tau_max / kd, 0.28 rad/s for the hip yaw.)
    const double qd = d->qvel[6 + j];
    const double tau = gains_.kp(j) * (qCommand(j) - d->qpos[7 + j]) +
                       gains_.kd(j) * (qdCommand(j) - qd) +
                       (tauFeedforward != nullptr ? (*tauFeedforward)(j) : d->qfrc_bias[6 + j]);
    const double limit = torqueLimit_(j);
    const double clamped = std::clamp(tau, -limit, limit);
    motorTorque_(j) = clamped;
    if (std::abs(tau) > limit) ++saturations_;
    d->ctrl[a] = clamped + gains_.kd(j) * qd;
  }
  mj_step2(m, d);
}

ContactReport Simulation::contacts() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  ContactReport r;
  // Per foot, over its support contacts: the tangential forces (world) and the normal forces.
  std::array<Vec3, 2> tangential{Vec3::Zero(), Vec3::Zero()};
  std::array<double, 2> normal{0.0, 0.0};
  Vec3 strike = Vec3::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool robot1 = b1 >= layout_.firstRobotBody, robot2 = b2 >= layout_.firstRobotBody;
    if (robot1 == robot2) continue;  // world-world (none) or robot-robot (filtered)
    const int robotGeom = robot1 ? c.geom1 : c.geom2;
    int foot = -1;
    if (robotGeom == layout_.footGeom[0]) foot = 0;
    if (robotGeom == layout_.footGeom[1]) foot = 1;
    if (foot < 0) {
      r.nonFootContact = true;
      continue;
    }
    mjtNum f[6];
    mj_contactForce(m, d, i, f);  // contact frame: f[0] normal, f[1], f[2] tangential
    // The contact frame's rows are its axes in world coordinates (first row: the normal, pointing
    // from geom1 to geom2); the force acts on geom2, so flip it when the foot is geom1.
    const double sign = robot1 ? -1.0 : 1.0;
    Vec3 axis[3];
    for (int k = 0; k < 3; ++k)
      axis[k] = Vec3(c.frame[3 * k], c.frame[3 * k + 1], c.frame[3 * k + 2]);
    const Vec3 normalForce = sign * f[0] * axis[0];
    const Vec3 tangentialForce = sign * (f[1] * axis[1] + f[2] * axis[2]);
    const Vec3 world = normalForce + tangentialForce;
    const auto k = static_cast<std::size_t>(foot);
    const mjtNum* o = d->site_xpos + 3 * layout_.frameSite[k == 0 ? 0 : 1];
    r.footForce[k] += world;
    r.footMoment[k] += (Vec3(c.pos[0], c.pos[1], c.pos[2]) - Vec3(o[0], o[1], o[2])).cross(world);
    ++r.footContacts;
    if (normalForce.z() >= options_.supportNormalMinZ * std::abs(f[0])) {
      tangential[k] += tangentialForce;
      normal[k] += f[0];
    } else {
      strike += world;
    }
  }
  r.riserForce = strike.norm();
  const double totalNormal = normal[0] + normal[1];
  if (totalNormal >= options_.minSupportFraction * weight_ && totalNormal > 0.0) {
    r.frictionRatio = (tangential[0] + tangential[1]).norm() / totalNormal;
  }
  for (std::size_t k = 0; k < 2; ++k) {
    if (normal[k] >= options_.minFootLoadFraction * weight_ && normal[k] > 0.0) {
      r.footFrictionRatio = std::max(r.footFrictionRatio, tangential[k].norm() / normal[k]);
    }
  }
  return r;
}

void Simulation::updateMovingObstacles(double t) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (std::size_t i = 0; i < movingObstacles_.size(); ++i) {
    const MovingObstacle& o = movingObstacles_[i];
    const Patch p = o.at(t);  // the terrain module's interpolation (no heap: the name is empty)
    const int body = obstacleBody_[i];
    const int mocap = m->body_mocapid[body];
    mjtNum* pos = d->mocap_pos + 3 * mocap;
    mjtNum* quat = d->mocap_quat + 4 * mocap;
    pos[0] = p.center.x();
    pos[1] = p.center.y();
    pos[2] = o.activeAt(t) ? p.height - obstacleHalfHeight_[i] : hiddenZ_;
    quat[0] = std::cos(0.5 * p.yaw);
    quat[1] = 0.0;
    quat[2] = 0.0;
    quat[3] = std::sin(0.5 * p.yaw);
    // The world poses mj_kinematics would compute (a mocap body's frame is its mocap pose).
    mju_copy3(d->xpos + 3 * body, pos);
    mju_copy4(d->xquat + 4 * body, quat);
    mju_quat2Mat(d->xmat + 9 * body, quat);
    for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
      mjtNum offset[3], q[4];
      mju_rotVecMat(offset, m->geom_pos + 3 * g, d->xmat + 9 * body);
      mju_add3(d->geom_xpos + 3 * g, pos, offset);
      mju_mulQuat(q, quat, m->geom_quat + 4 * g);
      mju_quat2Mat(d->geom_xmat + 9 * g, q);
    }
  }
}

Vec3 Simulation::com() const {
  const mjtNum* c = data_->subtree_com + 3 * layout_.rootBody;
  return {c[0], c[1], c[2]};
}

}  // namespace wos::sim
