#include "wos/sim/simulation.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>

#include "wos/core/error.hpp"
#include "wos/sim/robot_model.hpp"
#include "wos/sim/scene.hpp"

namespace wos::sim {

namespace {

// The id of the part `name` of type `type`, which `profile` names; a missing one is an
// InputError naming the profile's file and field (a bare model: a std::runtime_error).
int requireId(const mjModel* m, mjtObj type, const std::string& name, const RobotProfile& profile,
              const char* kind) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id >= 0) return id;
  if (!profile.file.empty()) {
    throw InputError(
        profile.file, profile.fieldNaming(name),
        std::string("the model (") + profile.model + ") has no " + kind + " of that name",
        "'" + name + "'");
  }
  throw std::runtime_error("robot model lacks the " + std::string(kind) + " '" + name +
                           "' (a bare model must follow the hrp4like naming; a robot profile "
                           "names the parts of any model: docs/robot.md)");
}

// A rotation stored row-major by MuJoCo (xmat, ximat, site_xmat).
Eigen::Matrix3d rotationOf(const mjtNum* rowMajor) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rowMajor);
}

// A 3-vector stored by MuJoCo (xpos, xipos, site_xpos).
Vec3 vectorOf(const mjtNum* v) {
  return {v[0], v[1], v[2]};
}

// The bounding box, in the sole site's frame, of the geom g at the model's reference pose.
void accumulateBounds(const mjModel* m, const mjData* d, int g, const Eigen::Matrix3d& siteR,
                      const Vec3& siteP, Vec2& lo, Vec2& hi) {
  const Eigen::Matrix3d r = rotationOf(d->geom_xmat + 9 * g);
  const Vec3 p = vectorOf(d->geom_xpos + 3 * g);
  const auto add = [&](const Vec3& local) {
    const Vec3 q = siteR.transpose() * (p + r * local - siteP);
    lo = lo.cwiseMin(q.head<2>());
    hi = hi.cwiseMax(q.head<2>());
  };
  const mjtNum* size = m->geom_size + 3 * g;
  Vec3 half;
  switch (m->geom_type[g]) {
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
        const float* q = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
        add(Vec3(q[0], q[1], q[2]));
      }
      return;
    }
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      half = Vec3(size[0], size[1], size[2]);
      break;
    case mjGEOM_SPHERE:
      half = Vec3::Constant(size[0]);
      break;
    case mjGEOM_CAPSULE:
      half = Vec3(size[0], size[0], size[1] + size[0]);
      break;
    case mjGEOM_CYLINDER:
      half = Vec3(size[0], size[0], size[1]);
      break;
    default:
      half = Vec3::Constant(m->geom_rbound[g]);
      break;
  }
  for (int c = 0; c < 8; ++c)
    add(Vec3((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
             (c & 4) ? half.z() : -half.z()));
}

}  // namespace

RobotLayout::RobotLayout(const mjModel* m, const RobotProfile& profile) {
  rootBody = requireId(m, mjOBJ_BODY, profile.baseBody, profile, "body");
  firstRobotBody = rootBody;
  const int root = requireId(m, mjOBJ_JOINT, profile.baseJoint, profile, "joint");
  if (m->jnt_type[root] != mjJNT_FREE || m->jnt_qposadr[root] != 0 || m->jnt_dofadr[root] != 0 ||
      m->jnt_bodyid[root] != rootBody) {
    throw std::runtime_error("robot model: '" + profile.baseJoint +
                             "' must be the first joint, free, on the base body '" +
                             profile.baseBody + "'");
  }
  jointCount = m->njnt - 1;
  for (int j = 1; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE || m->jnt_qposadr[j] != 6 + j || m->jnt_dofadr[j] != 5 + j) {
      throw std::runtime_error("robot model: every joint after '" + profile.baseJoint +
                               "' must be a hinge, in order");
    }
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    jointNames.emplace_back(name != nullptr ? name : "");
  }
  legJoint.assign(static_cast<std::size_t>(jointCount), 0);
  waistJoint.assign(static_cast<std::size_t>(jointCount), 0);
  for (const auto& [field, name] : profile.namedJoints()) {
    const int j = requireId(m, mjOBJ_JOINT, name, profile, "joint") - 1;
    if (j < 0)
      throw InputError(profile.source(), field, "is the floating base's joint", "'" + name + "'");
    if (field.rfind("joints.hip", 0) == 0 || field.rfind("joints.knee", 0) == 0 ||
        field.rfind("joints.ankle", 0) == 0)
      legJoint[static_cast<std::size_t>(j)] = 1;
    if (field.rfind("joints.waist", 0) == 0) waistJoint[static_cast<std::size_t>(j)] = 1;
  }
  for (const auto& [name, value] : profile.nominalPosture) {
    (void)value;
    (void)requireId(m, mjOBJ_JOINT, name, profile, "joint");
  }
  actuatorJoint.resize(static_cast<std::size_t>(m->nu));
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) throw std::runtime_error("actuator not on a joint");
    actuatorJoint[static_cast<std::size_t>(a)] = m->actuator_trnid[2 * a] - 1;
  }
  const auto site = [&](control::Frame f, const std::string& name) {
    frameSite[static_cast<std::size_t>(f)] = requireId(m, mjOBJ_SITE, name, profile, "site");
  };
  site(control::Frame::LeftSole, profile.feet[0].sole);
  site(control::Frame::RightSole, profile.feet[1].sole);
  site(control::Frame::Pelvis, profile.pelvis);
  site(control::Frame::Torso, profile.torso);
  site(control::Frame::Head, profile.head);
  geomFoot.assign(static_cast<std::size_t>(m->ngeom), -1);
  for (int side = 0; side < 2; ++side) {
    for (const std::string& name : profile.feet[side].geoms) {
      const int g = requireId(m, mjOBJ_GEOM, name, profile, "geom");
      if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)
        throw InputError(profile.source(), profile.fieldNaming(name),
                         "this foot geom collides with nothing (contype and conaffinity 0)",
                         "'" + name + "'");
      if (geomFoot[static_cast<std::size_t>(g)] >= 0)
        throw InputError(profile.source(), profile.fieldNaming(name), "the geom is on both feet",
                         "'" + name + "'");
      geomFoot[static_cast<std::size_t>(g)] = static_cast<signed char>(side);
      footGeoms[static_cast<std::size_t>(side)].push_back(g);
    }
  }
  // Sole rectangles: given, or from the foot geoms at the reference pose.
  DataPtr d = makeData(m);
  mj_kinematics(m, d.get());
  for (int side = 0; side < 2; ++side) {
    const FootProfile& fp = profile.feet[static_cast<std::size_t>(side)];
    FootGeometry& out = sole[static_cast<std::size_t>(side)];
    if (fp.size) {
      out.length = (*fp.size)[0];
      out.width = (*fp.size)[1];
      continue;
    }
    const int sid = frameSite[side == 0 ? static_cast<std::size_t>(control::Frame::LeftSole)
                                        : static_cast<std::size_t>(control::Frame::RightSole)];
    const Eigen::Matrix3d sr = rotationOf(d->site_xmat + 9 * sid);
    const Vec3 sp = vectorOf(d->site_xpos + 3 * sid);
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const int g : footGeoms[static_cast<std::size_t>(side)])
      accumulateBounds(m, d.get(), g, sr, sp, lo, hi);
    // Rounded to 0.1 mm: the reference pose's kinematics leave ~1e-16 m of rounding error.
    out.length = std::round(2e4 * std::min(-lo.x(), hi.x())) / 1e4;
    out.width = std::round(2e4 * std::min(-lo.y(), hi.y())) / 1e4;
    if (!(out.length > 0.01) || !(out.width > 0.01))
      throw InputError(profile.source(), side == 0 ? "feet.left" : "feet.right",
                       "the sole site lies outside its foot geoms (or they are under 1 cm): "
                       "give feet." +
                           std::string(side == 0 ? "left" : "right") + ".size",
                       fp.sole);
  }
}

ServoGains ServoGains::of(const RobotLayout& layout, const ServoGainSet& set) {
  ServoGains g;
  g.kp.resize(layout.jointCount);
  g.kd.resize(layout.jointCount);
  for (int i = 0; i < layout.jointCount; ++i) {
    const std::array<double, 2>& k = layout.legJoint[static_cast<std::size_t>(i)] != 0 ? set.legs
                                     : layout.waistJoint[static_cast<std::size_t>(i)] != 0
                                         ? set.waist
                                         : set.other;
    g.kp(i) = k[0];
    g.kd(i) = k[1];
  }
  return g;
}

ServoGains ServoGains::defaults(const RobotLayout& layout) {
  return of(layout, ServoGainSet{});
}

ServoGains ServoGains::derived(const RobotLayout& layout, double mass, double comHeight) {
  if (!(mass > 0.0) || !(comHeight > 0.0))
    throw std::invalid_argument("servo gains: the robot's mass and CoM height must be positive");
  const double stiffness = (mass * comHeight) / (kHrp4likeMass * kHrp4likeComHeight);
  const double time = std::sqrt(comHeight / kHrp4likeComHeight);
  ServoGains g = defaults(layout);
  g.kp *= stiffness;
  g.kd *= stiffness * time;
  return g;
}

double Simulation::mass() const {
  return weight_ / -model_->opt.gravity[2];
}

double Simulation::nominalComHeight() const {
  const mjModel* m = controllerModel();
  const DataPtr d = makeData(m);
  for (const auto& [name, value] : profile_.nominalPosture) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j >= 0) d->qpos[m->jnt_qposadr[j]] = value;
  }
  mj_kinematics(m, d.get());
  mj_comPos(m, d.get());
  const double com = d->subtree_com[3 * layout_.rootBody + 2];
  const int l = layout_.frameSite[static_cast<std::size_t>(control::Frame::LeftSole)];
  const int r = layout_.frameSite[static_cast<std::size_t>(control::Frame::RightSole)];
  return com - 0.5 * (d->site_xpos[3 * l + 2] + d->site_xpos[3 * r + 2]);
}

Simulation::Simulation(const Scenario& scenario, const Robot& robot,
                       const SimulationOptions& options)
    : xml_(sceneXml(scenario, robot.mjcf, options.scene)),
      profile_(robot.profile),
      model_(loadModelFromXml(xml_, "scene.xml")),
      data_(makeData(model_.get())),
      layout_(model_.get(), profile_),
      options_(options) {
  model_->opt.timestep = options.timestep;
  const std::string source = profile_.source();
  // The motors' torque limits (HRP-4's) are enforced by the servo law itself (servoStep), which
  // writes the joint torque as the actuator's input: MuJoCo must neither clamp nor scale it.
  torqueLimit_ = Eigen::VectorXd::Zero(layout_.jointCount);
  motorTorque_ = Eigen::VectorXd::Zero(layout_.jointCount);
  const auto profileValue = [](const std::vector<std::pair<std::string, double>>& table,
                               const std::string& joint) {
    for (const auto& [name, value] : table)
      if (name == joint) return value;
    return std::numeric_limits<double>::quiet_NaN();
  };
  for (int a = 0; a < model_->nu; ++a) {
    const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
    const std::string& joint = layout_.jointNames[static_cast<std::size_t>(j)];
    const char* actuatorName = mj_id2name(model_.get(), mjOBJ_ACTUATOR, a);
    const std::string actuator =
        actuatorName != nullptr ? actuatorName : "actuator " + std::to_string(a);
    const double gear = model_->actuator_gear[6 * a];
    if (model_->actuator_gaintype[a] != mjGAIN_FIXED ||
        model_->actuator_biastype[a] != mjBIAS_NONE ||
        model_->actuator_gainprm[mjNGAIN * a] != 1.0 || !(gear > 0.0)) {
      throw InputError(source, "actuator '" + actuator + "'",
                       "only torque motors (<motor>, positive gear) can be driven: wos closes the "
                       "joint servo loop itself",
                       "joint '" + joint + "'");
    }
    double limit = std::numeric_limits<double>::quiet_NaN();
    const double* ctrl = model_->actuator_ctrlrange + 2 * a;
    const double* force = model_->actuator_forcerange + 2 * a;
    switch (profile_.torqueLimits) {
      case LimitSource::Ctrlrange:
        if (model_->actuator_ctrllimited[a] != 0 && ctrl[0] < 0.0 && ctrl[1] > 0.0)
          limit = gear * std::min(-ctrl[0], ctrl[1]);
        // A forcerange as well (MuJoCo would clamp at both): the smaller.
        if (model_->actuator_forcelimited[a] != 0 && force[0] < 0.0 && force[1] > 0.0)
          limit = std::min(limit, std::min(-force[0], force[1]));
        break;
      case LimitSource::Forcerange:
        if (model_->actuator_forcelimited[a] != 0 && force[0] < 0.0 && force[1] > 0.0)
          limit = std::min(-force[0], force[1]);
        break;
      case LimitSource::Profile:
        limit = profileValue(profile_.torqueValues, joint);
        break;
      default:
        break;
    }
    if (!(limit > 0.0) || !std::isfinite(limit)) {
      const char* what = profile_.torqueLimits == LimitSource::Ctrlrange
                             ? "needs a symmetric ctrlrange (its torque limit, limits.torque: "
                               "ctrlrange)"
                         : profile_.torqueLimits == LimitSource::Forcerange
                             ? "needs a symmetric forcerange or actuatorfrcrange (limits.torque: "
                               "forcerange)"
                             : "needs its torque limit in limits.torque_values";
      throw InputError(source, "actuator '" + actuator + "'", what, "joint '" + joint + "'");
    }
    torqueLimit_(j) = limit;
    model_->actuator_ctrllimited[a] = 0;
    model_->actuator_forcelimited[a] = 0;
    model_->actuator_gear[6 * a] = 1.0;
  }
  // Joint speed limits [rad/s]: the model's custom numerics "wos_speed_limit_<joint>", or the
  // profile's table.
  speedLimit_ =
      Eigen::VectorXd::Constant(layout_.jointCount, std::numeric_limits<double>::infinity());
  for (int j = 0; j < layout_.jointCount; ++j) {
    const std::string& joint = layout_.jointNames[static_cast<std::size_t>(j)];
    if (profile_.speedLimits == LimitSource::Profile) {
      const double v = profileValue(profile_.speedValues, joint);
      if (std::isfinite(v)) speedLimit_(j) = v;
      continue;
    }
    if (profile_.speedLimits != LimitSource::Numeric) continue;
    const std::string name = "wos_speed_limit_" + joint;
    const int id = mj_name2id(model_.get(), mjOBJ_NUMERIC, name.c_str());
    if (id < 0) continue;
    if (model_->numeric_size[id] < 1 || !(model_->numeric_data[model_->numeric_adr[id]] > 0.0)) {
      throw std::runtime_error("robot model: numeric '" + name + "' must hold one positive value");
    }
    speedLimit_(j) = model_->numeric_data[model_->numeric_adr[id]];
  }
  for (const auto& table : {&profile_.torqueValues, &profile_.speedValues})
    for (const auto& [joint, value] : *table)
      if (mj_name2id(model_.get(), mjOBJ_JOINT, joint.c_str()) < 0)
        throw InputError(source,
                         std::string(table == &profile_.torqueValues ? "limits.torque_values."
                                                                     : "limits.speed_values.") +
                             joint,
                         "the model has no joint of that name", "'" + joint + "'");
  if (!(options.armatureScale > 0.0) || !std::isfinite(options.armatureScale)) {
    throw std::invalid_argument("simulation: the armature scale must be positive");
  }
  for (int j = 0; j < layout_.jointCount; ++j) model_->dof_armature[6 + j] *= options.armatureScale;
  applyContactSettings(options.contact);
  jointSpeed_ = Eigen::VectorXd::Zero(layout_.jointCount);
  ctrlTorque_ = Eigen::VectorXd::Zero(layout_.jointCount);
  saturated_.assign(static_cast<std::size_t>(layout_.jointCount), 0);
  released_.assign(static_cast<std::size_t>(layout_.jointCount), 0);
  massDiagonal_ = Eigen::VectorXd::Zero(layout_.jointCount);
  savedQpos_.resize(model_->nq);
  savedQvel_.resize(model_->nv);
  savedWarmstart_.resize(model_->nv);
  const double comHeight = nominalComHeight();
  lengthScale_ = comHeight / ServoGains::kHrp4likeComHeight;
  if (std::abs(lengthScale_ - 1.0) < 1e-9) lengthScale_ = 1.0;
  if (!(lengthScale_ > 0.0))
    throw std::runtime_error("robot model: its CoM is not above its soles at its nominal posture");
  if (profile_.servoGains) {
    setServoGains(ServoGains::of(layout_, *profile_.servoGains));
  } else {
    double mass = 0.0;  // the model as compiled (the controller's), before any model error
    for (int b = layout_.firstRobotBody; b < model_->nbody; ++b) mass += model_->body_mass[b];
    setServoGains(ServoGains::derived(layout_, mass, comHeight));
  }
  if (options.modelErrorSeed != 0) applyModelError(options);
  if (options.heavySoles) applyHeavySoles();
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
  // The servos' damping is integrated by servoStep itself (with the constraints), not by MuJoCo.
  for (int j = 0; j < layout_.jointCount; ++j) model_->dof_damping[6 + j] = 0.0;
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
  mjModel* m = model_.get();
  mjData* d = data_.get();
  // mj_step1 computes the position and velocity stages (qfrc_bias among them) of this state.
  mj_step1(m, d);
  const int nj = layout_.jointCount;
  // The servo law of each joint: tau = kp (q^r - q) + kd (qdot^r - qdot) + tau_ff, within the
  // motor's torque limit and speed envelope [lo, hi].
  const auto bounds = [this](int j, double qd) {
    const double limit = torqueLimit_(j);
    double lo = -limit, hi = limit;
    const double vmax = speedLimit_(j);
    if (options_.speedDerating > 0.0 && std::isfinite(vmax)) {
      // Torque in the direction of motion tapers to zero at the speed limit.
      const double knee = (1.0 - options_.speedDerating) * vmax;
      const double scale = std::clamp((vmax - std::abs(qd)) / (vmax - knee), 0.0, 1.0);
      if (qd > 0.0) hi = limit * scale;
      if (qd < 0.0) lo = -limit * scale;
    } else if (options_.speedDerating == 0.0 && std::isfinite(vmax) && std::abs(qd) >= vmax) {
      if (qd > 0.0) hi = 0.0;
      if (qd < 0.0) lo = 0.0;
    }
    return std::pair<double, double>(lo, hi);
  };
  for (int a = 0; a < m->nu; ++a) {
    const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
    ctrlTorque_(j) = gains_.kp(j) * (qCommand(j) - d->qpos[7 + j]) + gains_.kd(j) * qdCommand(j) +
                     (tauFeedforward != nullptr ? (*tauFeedforward)(j) : d->qfrc_bias[6 + j]);
  }
  // The damping -kd qdot of an unsaturated joint is integrated implicitly, as applied torque
  // pd - kd qdot_next (stable on light links). MuJoCo's own implicit damping (dof_damping in its
  // Euler step) corrects the accelerations after the constraint solver, which computed the contact
  // forces without it: with the legs' kd = 150 N m s/rad the stance foot then slid and twisted
  // 6-8 mm per stance at a friction ratio of 0.1 (halved at a 1 ms step). Here the same implicit
  // Euler step, M (v' - v) = h (f + pd - kd v'), is written as (M + h kd) (v' - v) = h (f + pd - kd
  // v): the actuator sends pd - kd v and h kd is added to the joint's diagonal of the mass matrix
  // before the constraints are projected, so that the contact forces are solved with the damping
  // in. A saturated joint: exactly the bound on its side (saturated_: -1 the lower, +1 the upper),
  // no damping. Which joints saturate is decided by the implicit torque, never by one evaluated
  // with the present velocity: on a light link (an ankle roll) the present velocity's damping
  // overestimates the torque many times, and a joint saturated on that estimate was driven to the
  // opposite bound at the next step, bang-bang at 250 Hz (Rod 2: 9.8 rad/s at the ankle roll,
  // 1.8 kN under the other foot). The first guess is the previous step's; each step is then
  // integrated again until the guess is consistent: an unsaturated joint whose implicit torque came
  // out beyond a bound saturates on that side, a saturated one whose implicit torque came out
  // inside its bound is released (for one joint both rules lead to the unique solution of the
  // clamped implicit law).
  std::copy(d->qpos, d->qpos + m->nq, savedQpos_.data());
  std::copy(d->qvel, d->qvel + m->nv, savedQvel_.data());
  std::copy(d->qacc_warmstart, d->qacc_warmstart + m->nv, savedWarmstart_.data());
  for (int j = 0; j < nj; ++j) massDiagonal_(j) = d->qM[m->dof_Madr[6 + j]];
  const double time = d->time;
  const double h = m->opt.timestep;
  // A joint changes its guess at most three times (saturated, released once, saturated again),
  // so this bound is not reached; if it were, the joints beyond their bounds are saturated and
  // the step integrated a last time, which stands.
  const int maxRedos = 2 * m->nu;
  std::fill(released_.begin(), released_.end(), 0);
  for (int attempt = 0;; ++attempt) {
    for (int a = 0; a < m->nu; ++a) {
      const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
      const auto [lo, hi] = bounds(j, savedQvel_(6 + j));
      const signed char side = saturated_[static_cast<std::size_t>(j)];
      if (side != 0) {
        d->ctrl[a] = side > 0 ? hi : lo;
        d->qM[m->dof_Madr[6 + j]] = massDiagonal_(j);
      } else {
        d->ctrl[a] = ctrlTorque_(j) - gains_.kd(j) * savedQvel_(6 + j);
        d->qM[m->dof_Madr[6 + j]] = massDiagonal_(j) + h * gains_.kd(j);
      }
    }
    mj_factorM(m, d);
    mj_projectConstraint(m, d);
    mj_step2(m, d);
    // The torque each motor applied over the step, its implicit damping included.
    bool redo = false;
    for (int a = 0; a < m->nu; ++a) {
      const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
      const auto [lo, hi] = bounds(j, savedQvel_(6 + j));
      signed char& side = saturated_[static_cast<std::size_t>(j)];
      const double law = ctrlTorque_(j) - gains_.kd(j) * d->qvel[6 + j];  // the law, implicit
      const double applied = side != 0 ? d->ctrl[a] : law;
      motorTorque_(j) = applied;
      if (side == 0 && (applied < lo - 1e-9 || applied > hi + 1e-9)) {
        side = applied > hi ? 1 : -1;
        redo = true;
      } else if (released_[static_cast<std::size_t>(j)] == 0 &&
                 ((side > 0 && law < hi - 1e-9) || (side < 0 && law > lo + 1e-9))) {
        // Released once per step at most: with the contacts' coupling, a joint could otherwise
        // go back and forth between the two guesses.
        side = 0;
        released_[static_cast<std::size_t>(j)] = 1;
        redo = true;
      }
    }
    if (!redo || attempt > maxRedos) break;
    if (attempt == maxRedos) {
      // Out of redos (coupled joints that keep changing their guesses): no motor may leave its
      // bounds, so every joint beyond them is saturated and the step integrated once more.
      for (int a = 0; a < m->nu; ++a) {
        const int j = layout_.actuatorJoint[static_cast<std::size_t>(a)];
        const auto [lo, hi] = bounds(j, savedQvel_(6 + j));
        signed char& side = saturated_[static_cast<std::size_t>(j)];
        if (side == 0 && (motorTorque_(j) < lo || motorTorque_(j) > hi))
          side = motorTorque_(j) > hi ? 1 : -1;
      }
    }
    // Re-integrate the step from the state mj_step1 saw, with the new guesses.
    ++redos_;
    std::copy(savedQpos_.data(), savedQpos_.data() + m->nq, d->qpos);
    std::copy(savedQvel_.data(), savedQvel_.data() + m->nv, d->qvel);
    std::copy(savedWarmstart_.data(), savedWarmstart_.data() + m->nv, d->qacc_warmstart);
    d->time = time;
  }
  for (int j = 0; j < nj; ++j) {
    if (saturated_[static_cast<std::size_t>(j)] != 0) ++saturations_;
    jointSpeed_(j) = d->qvel[6 + j];
  }
}

void Simulation::applyContactSettings(const ContactSettings& c) {
  mjModel* m = model_.get();
  if (!(c.friction > 0.0) || !std::isfinite(c.friction)) {
    throw std::invalid_argument("simulation: the friction coefficient must be positive");
  }
  if (!(c.impratio >= 1.0 && c.impratio <= 1000.0)) {
    throw std::invalid_argument("simulation: impratio must lie in [1, 1000]");
  }
  m->opt.impratio = c.impratio;
  const double other = c.otherFriction > 0.0 ? c.otherFriction : c.friction;
  for (int g = 0; g < m->ngeom; ++g) {
    const bool robot = m->geom_bodyid[g] >= layout_.firstRobotBody;
    const bool foot = layout_.geomFoot[static_cast<std::size_t>(g)] >= 0;
    mjtNum* f = m->geom_friction + 3 * g;
    if (foot) {
      f[0] = c.friction;
      f[1] = c.torsionalFriction;
      f[2] = c.rollingFriction;
      m->geom_priority[g] = 1;
      m->geom_solref[mjNREF * g] = c.solref[0];
      m->geom_solref[mjNREF * g + 1] = c.solref[1];
      for (int k = 0; k < 3; ++k)
        m->geom_solimp[mjNIMP * g + k] = c.solimp[static_cast<std::size_t>(k)];
    } else {
      f[0] = robot ? other : c.friction;
      m->geom_priority[g] = 0;
    }
  }
}

void Simulation::applyModelError(const SimulationOptions& o) {
  if (!(o.massError >= 0.0 && o.massError < 1.0) || !(o.comError >= 0.0 && o.comError < 0.1)) {
    throw std::invalid_argument("simulation: model error bounds out of range");
  }
  keepNominalModel();
  mjModel* m = model_.get();
  std::mt19937_64 rng(o.modelErrorSeed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int b = layout_.firstRobotBody; b < m->nbody; ++b) {
    if (m->body_mass[b] <= 0.0) continue;
    const double factor = 1.0 + o.massError * unit(rng);
    m->body_mass[b] *= factor;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= factor;
    // A uniformly random point of the ball of radius comError.
    Vec3 offset;
    do {
      offset = Vec3(unit(rng), unit(rng), unit(rng));
    } while (offset.squaredNorm() > 1.0);
    for (int k = 0; k < 3; ++k) m->body_ipos[3 * b + k] += o.comError * offset(k);
  }
  mj_setConst(m, data_.get());
}

void Simulation::keepNominalModel() {
  if (nominal_) return;  // kept before an earlier change of the simulated model
  nominal_.reset(mj_copyModel(nullptr, model_.get()));
  if (!nominal_) throw std::runtime_error("simulation: cannot copy the model");
}

void Simulation::applyHeavySoles() {
  keepNominalModel();
  mjModel* m = model_.get();
  for (const std::vector<int>& geoms : layout_.footGeoms) {
    const int b = m->geom_bodyid[geoms.front()];
    m->body_mass[b] = 1.0;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] = 1.0;
  }
  for (int j = 0; j < layout_.jointCount; ++j) m->dof_armature[6 + j] = 0.0;
  mj_setConst(m, data_.get());
}

Vec3 Simulation::framePosition(control::Frame f) const {
  const mjtNum* p = data_->site_xpos + 3 * layout_.frameSite[static_cast<std::size_t>(f)];
  return {p[0], p[1], p[2]};
}

Eigen::Matrix3d Simulation::frameRotation(control::Frame f) const {
  return rotationOf(data_->site_xmat + 9 * layout_.frameSite[static_cast<std::size_t>(f)]);
}

void Simulation::setBaseWrench(const Vec3& force, const Vec3& torque) {
  mjtNum* x = data_->xfrc_applied + 6 * layout_.rootBody;
  for (int k = 0; k < 3; ++k) {
    x[k] = force(k);
    x[3 + k] = torque(k);
  }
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
    const int foot = layout_.geomFoot[static_cast<std::size_t>(robotGeom)];
    if (foot < 0) {
      if (!r.nonFootContact) r.nonFootGeom = robotGeom;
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
  r.supportNormal = normal;
  const double totalNormal = normal[0] + normal[1];
  if (totalNormal >= options_.minSupportFraction * weight_ && totalNormal > 0.0) {
    r.frictionRatio = (tangential[0] + tangential[1]).norm() / totalNormal;
    r.frictionMeasured = true;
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

double Simulation::time() const {
  return data_->time;
}

double Simulation::baseHeight() const {
  return data_->qpos[2];
}

Vec3 Simulation::basePosition() const {
  return {data_->qpos[0], data_->qpos[1], data_->qpos[2]};
}

int Simulation::nq() const {
  return model_->nq;
}

int Simulation::nv() const {
  return model_->nv;
}

int Simulation::geomCount() const {
  return model_->ngeom;
}

std::string Simulation::geomName(int i) const {
  const mjModel* m = model_.get();
  if (i < 0 || i >= m->ngeom) return "geom " + std::to_string(i);
  const char* g = mj_id2name(m, mjOBJ_GEOM, i);
  if (g != nullptr && *g != '\0') return g;
  const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[i]);
  if (b != nullptr && *b != '\0') return std::string("a geom of ") + b;
  return "geom " + std::to_string(i);
}

Eigen::VectorXd Simulation::referenceConfiguration() const {
  return Eigen::Map<const Eigen::VectorXd>(model_->qpos0, model_->nq);
}

bool Simulation::jointRange(const std::string& name, double margin, double& lower,
                            double& upper) const {
  const int id = mj_name2id(model_.get(), mjOBJ_JOINT, name.c_str());
  if (id < 0 || !model_->jnt_limited[id]) return false;
  const double lo = model_->jnt_range[2 * id] + margin, hi = model_->jnt_range[2 * id + 1] - margin;
  if (!(lo < hi)) return false;
  lower = lo;
  upper = hi;
  return true;
}

Vec3 Simulation::com() const {
  const mjtNum* c = data_->subtree_com + 3 * layout_.rootBody;
  return {c[0], c[1], c[2]};
}

namespace {

// Simulation::jointLoadInertia at the state of `d`.
double loadInertia(const mjModel* m, const mjData* d, const RobotLayout& layout, int j,
                   bool distal) {
  const int jid = j + 1;
  const int child = m->jnt_bodyid[jid];
  const Vec3 axis = vectorOf(d->xaxis + 3 * jid), anchor = vectorOf(d->xanchor + 3 * jid);
  double inertia = 0.0;
  for (int b = layout.firstRobotBody; b < m->nbody; ++b) {
    bool inSubtree = false;
    for (int a = b; a > 0; a = m->body_parentid[a])
      if (a == child) inSubtree = true;
    if (inSubtree != distal) continue;
    const Eigen::Matrix3d r = rotationOf(d->ximat + 9 * b);
    const Vec3 principal(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                         m->body_inertia[3 * b + 2]);
    const Vec3 local = r.transpose() * axis;
    const Vec3 c = vectorOf(d->xipos + 3 * b);
    inertia +=
        local.cwiseAbs2().dot(principal) + m->body_mass[b] * (c - anchor).cross(axis).squaredNorm();
  }
  return inertia;
}

}  // namespace

double Simulation::jointLoadInertia(int j, bool distal) const {
  return loadInertia(model_.get(), data_.get(), layout_, j, distal);
}

std::vector<std::string> Simulation::sanityWarnings() const {
  const mjModel* m = model_.get();
  // At the model's reference pose.
  const DataPtr reference = makeData(m);
  mjData* d = reference.get();
  mj_kinematics(m, d);
  std::vector<std::string> out;
  char buf[512];
  const auto bodyName = [m](int b) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    return n != nullptr ? std::string(n) : "body " + std::to_string(b);
  };
  // 1. Inertia beyond what the mass allows within the reach of the link's geoms: a solid inside a
  // ball of radius R about its frame has principal moments at most m (R + |c|)^2 about its CoM c.
  for (int b = layout_.firstRobotBody; b < m->nbody; ++b) {
    const double mass = m->body_mass[b];
    double reach = 0.0;
    int geoms = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b) continue;
      ++geoms;
      const Vec3 p(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
      reach = std::max(reach, p.norm() + m->geom_rbound[g]);
    }
    if (geoms == 0 || !(mass > 0.0)) continue;
    const Vec3 c(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]);
    const double bound = mass * (reach + c.norm()) * (reach + c.norm());
    const double largest =
        std::max({m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]});
    if (largest > 2.0 * bound) {
      std::snprintf(buf, sizeof buf,
                    "link '%s': principal inertia %.3g kg m^2, %.0f times what its %.3g kg allow "
                    "within its geoms' reach of %.3f m (%.3g kg m^2); check its <inertial>",
                    bodyName(b).c_str(), largest, largest / bound, mass, reach, bound);
      out.emplace_back(buf);
    }
  }
  // 2. Nothing but the feet collides: a fall is then seen only by the waist height.
  int colliding = 0;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] >= layout_.firstRobotBody &&
        layout_.geomFoot[static_cast<std::size_t>(g)] < 0 &&
        (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0))
      ++colliding;
  if (colliding == 0)
    out.emplace_back(
        "no collision geometry but the feet: a knee, hand or head touching the ground is not seen "
        "as a fall, only a waist below WalkLoopOptions::minBaseHeight");
  // 3. No armature, light distal links: the servo's natural frequency on them beyond what the
  // physics step integrates (omega h > 1).
  for (int j = 0; j < layout_.jointCount; ++j) {
    if (m->dof_armature[6 + j] > 0.0) continue;
    const double load = loadInertia(m, d, layout_, j, true);
    const double omega = std::sqrt(gains_.kp(j) / std::max(load, 1e-12));
    if (omega * m->opt.timestep > 1.0) {
      std::snprintf(
          buf, sizeof buf,
          "joint '%s': no armature and %.3g kg m^2 of links beyond it: its servo's stiffness "
          "(kp %.0f N m/rad) alone would ring at %.0f rad/s, beyond what the %.1f ms "
          "physics step resolves, so the joint is held by the servo's implicitly "
          "integrated damping; a real motor adds its rotor inertia x gear ratio^2: give "
          "it as the joint's armature",
          layout_.jointNames[static_cast<std::size_t>(j)].c_str(), load, gains_.kp(j), omega,
          1e3 * m->opt.timestep);
      out.emplace_back(buf);
    }
  }
  return out;
}

Robot readRobot(const std::string& path) {
  const std::string file = path.empty() ? defaultRobotPath() : path;
  const auto model = [](const std::string& f, const std::string& freeJoint) {
    return std::filesystem::path(f).extension() == ".urdf" ? mjcfFromUrdf(f, freeJoint)
                                                           : loadRobotModel(f);
  };
  Robot robot = isRobotProfilePath(file) ? [&] {
    RobotProfile profile = readRobotProfile(file);
    std::string xml = addProfileSites(model(profile.model, profile.baseJoint), profile);
    return Robot(std::move(xml), std::move(profile));
  }()
                                         : Robot(model(file, RobotProfile{}.baseJoint));
  if (robot.profile.model.empty()) robot.profile.model = file;
  robot.warnings = checkRobotModel(robot, file, &robot);
  return robot;
}

std::vector<std::string> checkRobotModel(const Robot& robot, const std::string& path,
                                         Robot* found) {
  const std::string model = robot.profile.model.empty() ? path : robot.profile.model;
  const std::string name = std::filesystem::path(model).filename().string();
  try {
    (void)loadModelFromXml(robot.mjcf, name.empty() ? std::string("robot.xml") : name);
  } catch (const std::exception& e) {
    throw InputError(model, "robot model", e.what());
  }
  // A 4 x 4 m floor, the feet 0.2 m apart at its centre.
  Scenario flat;
  flat.name = "robot model check";
  flat.bounds = {Vec2(-2.0, -2.0), Vec2(2.0, 2.0)};
  flat.patches.push_back({Vec2::Zero(), Vec2(4.0, 4.0), 0.0, 0.0, "floor"});
  flat.startLeft = {Vec2(0.0, 0.1), 0.0};
  flat.startRight = {Vec2(0.0, -0.1), 0.0};
  flat.goal = {Vec2(1.0, 0.0), 0.5};
  try {
    const Simulation sim(flat, robot);
    if (found != nullptr) {
      found->sole = sim.layout().commonSole();
      found->lengthScale = sim.lengthScale();
    }
    return sim.sanityWarnings();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "robot model", e.what());
  }
}

}  // namespace wos::sim
