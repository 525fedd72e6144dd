#include "wos/control/whole_body_ik.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wos::control {

Vec3 rotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d rotationZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).matrix();
}

namespace {
constexpr int kLevel1Rows = 15;
constexpr int kLevel2TaskRows = 8;  // waist 3, neck 2, CoM height 1, swing sole tilt 2
}  // namespace

WholeBodyIk::WholeBodyIk(const KinematicModel& model, const Eigen::VectorXd& nominalPosture,
                         IkSettings settings)
    : settings_(settings),
      nv_(model.nv()),
      nj_(model.jointCount()),
      neckYaw_(settings.neckYawJoint != -1 ? std::max(-1, settings.neckYawJoint)
                                           : model.jointIndex("NECK_Y")),
      neckPitch_(settings.neckPitchJoint != -1 ? std::max(-1, settings.neckPitchJoint)
                                               : model.jointIndex("NECK_P")),
      nominal_(nominalPosture),
      jacobian6_(6, nv_),
      j1_(kLevel1Rows, nv_),
      j1Free_(kLevel1Rows, nv_),
      j2_(kLevel2TaskRows + nj_, nv_),
      j2Free_(kLevel2TaskRows + nj_, nv_),
      r1_(kLevel1Rows),
      r2_(kLevel2TaskRows + nj_),
      w2_(kLevel2TaskRows + nj_),
      r1w_(kLevel1Rows),
      r2w_(kLevel2TaskRows + nj_),
      fixed_(Eigen::VectorXd::Zero(nv_)),
      g1_(kLevel1Rows, kLevel1Rows),
      y1_(kLevel1Rows, nv_),
      n1_(nv_, nv_),
      a2_(kLevel2TaskRows + nj_, nv_),
      a2w_(kLevel2TaskRows + nj_, nv_),
      h2_(nv_, nv_),
      v1_(nv_),
      b2_(nv_),
      z_(nv_),
      v_(nv_),
      llt1_(kLevel1Rows),
      ldlt2_(nv_),
      locked_(static_cast<std::size_t>(nj_), 0),
      lastRates_(Eigen::VectorXd::Zero(nj_)) {
  setSettings(settings);
  if (nominal_.size() != nj_) nominal_ = Eigen::VectorXd::Zero(nj_);
  // Factorise once so that the decompositions' state is defined: Eigen leaves their status
  // uninitialised until compute(), and copying a WholeBodyIk (the walk loop's roll-outs) would
  // read it (undefined behaviour, caught by UBSan).
  llt1_.compute(Eigen::MatrixXd::Identity(kLevel1Rows, kLevel1Rows));
  ldlt2_.compute(Eigen::MatrixXd::Identity(nv_, nv_));
}

void WholeBodyIk::buildTasks(KinematicModel& model, const Eigen::VectorXd& q,
                             const IkReference& ref) {
  model.setConfiguration(q);
  const IkSettings& s = settings_;

  // Level 1: feet (rows 0-5 left, 6-11 right) and CoM (rows 12-14).
  const FootReference* feet[2] = {&ref.left, &ref.right};
  const Frame frames[2] = {Frame::LeftSole, Frame::RightSole};
  Vec3* footErrors[2] = {&errors_.leftFoot, &errors_.rightFoot};
  for (int i = 0; i < 2; ++i) {
    const FootReference& f = *feet[i];
    const Pose pose = model.framePose(frames[i]);
    model.frameJacobian(frames[i], jacobian6_);
    j1_.middleRows(6 * i, 6) = jacobian6_;
    const Vec3 ePos = f.position - pose.position;
    const Eigen::Matrix3d target =
        f.tilt.isZero()
            ? rotationZ(f.yaw)
            : Eigen::Matrix3d(
                  Eigen::AngleAxisd(f.tilt.norm(), Vec3(f.tilt.x(), f.tilt.y(), 0.0).normalized())
                      .matrix() *
                  rotationZ(f.yaw));
    const Vec3 eRot = rotationVector(target * pose.rotation.transpose());
    *footErrors[i] = ePos;
    if (f.inContact) {
      r1_.segment<3>(6 * i) = s.contactGain * ePos;
      r1_.segment<3>(6 * i + 3) = s.contactGain * eRot;
    } else {
      r1_.segment<3>(6 * i) = f.velocity + s.swingGain * ePos;
      r1_.segment<3>(6 * i + 3) = Vec3(0.0, 0.0, f.yawRate) + s.swingGain * eRot;
    }
  }
  model.comJacobian(j1_.middleRows(12, 3));
  for (const int i : settings_.postureOnlyJoints) j1_.col(6 + i).setZero();
  errors_.com = ref.comPosition - model.com();
  r1_.segment<3>(12) = ref.comVelocity + s.comGain * errors_.com;

  // Level 2: waist orientation (rows 0-2), neck (3-4), posture (5..), CoM height (5 + nj), swing
  // sole tilt (6 + nj, 7 + nj).
  j2_.setZero();
  model.frameJacobian(Frame::Pelvis, jacobian6_);
  j2_.topRows(3) = jacobian6_.bottomRows(3);
  const Pose pelvis = model.framePose(Frame::Pelvis);
  errors_.torso = rotationVector(rotationZ(ref.torsoYaw) * pelvis.rotation.transpose());
  r2_.head<3>() = Vec3(0.0, 0.0, ref.torsoYawRate) + s.torsoGain * errors_.torso;
  w2_.head<3>().setConstant(s.torsoWeight);
  const int neck[2] = {neckYaw_, neckPitch_};
  const double neckTarget[2] = {ref.neckYaw, ref.neckPitch};
  for (int k = 0; k < 2; ++k) {
    if (neck[k] >= 0) {
      j2_(3 + k, 6 + neck[k]) = 1.0;
      r2_(3 + k) = s.neckGain * (neckTarget[k] - q(7 + neck[k]));
      w2_(3 + k) = s.neckWeight;
    } else {
      r2_(3 + k) = 0.0;
      w2_(3 + k) = 0.0;
    }
  }
  for (int i = 0; i < nj_; ++i) {
    j2_(5 + i, 6 + i) = 1.0;
    r2_(5 + i) = s.postureGain * (nominal_(i) - q(7 + i));
    w2_(5 + i) = s.postureWeight;
  }
  const int comZ = 5 + nj_;  // level-2 row of the CoM height
  r2_(comZ) = 0.0;
  w2_(comZ) = 0.0;
  if (s.comHeightWeight > 0.0) {
    // The CoM height moves to level 2; its level-1 row is void.
    j2_.row(comZ) = j1_.row(14);
    r2_(comZ) = r1_(14);
    w2_(comZ) = s.comHeightWeight;
    j1_.row(14).setZero();
    r1_(14) = 0.0;
  }
  const int tilt = 6 + nj_;  // level-2 rows of the swing sole's roll and pitch
  r2_.segment<2>(tilt).setZero();
  w2_.segment<2>(tilt).setZero();
  if (s.swingTiltWeight > 0.0) {
    // The swing sole's rotations about the world x and y axes move to level 2; their level-1
    // rows are void (the first foot not in contact; both in contact: none).
    for (int i = 0; i < 2; ++i) {
      if (feet[i]->inContact) continue;
      for (int k = 0; k < 2; ++k) {
        const int row = 6 * i + 3 + k;
        j2_.row(tilt + k) = j1_.row(row);
        r2_(tilt + k) = r1_(row);
        w2_(tilt + k) = s.swingTiltWeight;
        j1_.row(row).setZero();
        r1_(row) = 0.0;
      }
      break;
    }
  }
}

void WholeBodyIk::solveLevels() {
  j1Free_ = j1_;
  j2Free_ = j2_;
  // Joints held at a fixed rate (rate saturation) move to the right-hand sides; locked joints
  // have rate 0.
  r1w_ = r1_;
  r2w_ = r2_;
  if (anyFixed_) {
    r1w_.noalias() -= j1_ * fixed_;
    r2w_.noalias() -= j2_ * fixed_;
  }
  for (int i = 0; i < nj_; ++i) {
    if (locked_[static_cast<std::size_t>(i)]) {
      j1Free_.col(6 + i).setZero();
      j2Free_.col(6 + i).setZero();
    }
  }
  // Level 1: v1 = J1^T (J1 J1^T + l1 I)^-1 r1, N1 = I - J1^T (J1 J1^T + l1 I)^-1 J1.
  g1_.noalias() = j1Free_ * j1Free_.transpose();
  g1_.diagonal().array() += settings_.damping1;
  llt1_.compute(g1_);
  y1_ = j1Free_;
  llt1_.solveInPlace(y1_);
  v1_.noalias() = y1_.transpose() * r1w_;
  n1_.setIdentity();
  n1_.noalias() -= j1Free_.transpose() * y1_;
  for (int i = 0; i < nj_; ++i) {
    if (locked_[static_cast<std::size_t>(i)]) {
      n1_.row(6 + i).setZero();
      n1_.col(6 + i).setZero();
    }
  }
  // Level 2: z = argmin |J2 (v1 + N1 z) - r2|_W^2 + l2 |z|^2; v = v1 + N1 z.
  a2_.noalias() = j2Free_ * n1_;
  r2w_.noalias() -= j2Free_ * v1_;  // the level-2 residual target
  a2w_.noalias() = w2_.asDiagonal() * a2_;
  h2_.noalias() = a2_.transpose() * a2w_;
  h2_.diagonal().array() += settings_.damping2;
  b2_.noalias() = a2w_.transpose() * r2w_;
  ldlt2_.compute(h2_);
  z_ = b2_;
  ldlt2_.solveInPlace(z_);
  v_ = v1_;
  v_.noalias() += n1_ * z_;
  if (anyFixed_) v_ += fixed_;
}

void WholeBodyIk::limitRates(const KinematicModel& model, const Eigen::VectorXd& jointCommand,
                             int i, double dt, double& lo, double& hi) const {
  // The rates that keep joint i within its range minus the margin at the end of this step, and
  // with a damper gain k, at most k times its distance to that bound (k = 1/dt: reach the bound at
  // the end of the step); a joint already past the margin may always move back.
  const double lower = model.jointLower(i) + settings_.jointLimitMargin;
  const double upper = model.jointUpper(i) - settings_.jointLimitMargin;
  const double q = jointCommand(i);
  const double k =
      settings_.jointLimitGain > 0.0 ? std::min(settings_.jointLimitGain, 1.0 / dt) : 1.0 / dt;
  lo = std::min(0.0, -k * (q - lower));
  hi = std::max(0.0, k * (upper - q));
}

const Eigen::VectorXd& WholeBodyIk::solve(KinematicModel& model, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& jointCommand,
                                          const IkReference& ref, double dt) {
  buildTasks(model, q, ref);
  std::fill(locked_.begin(), locked_.end(), 0);
  fixed_.setZero();
  anyFixed_ = false;
  const bool perJoint = rateLimits_.size() == nj_;
  int lockedCount = 0, saturatedCount = 0;
  for (int iter = 0; iter <= settings_.maxLockIterations; ++iter) {
    solveLevels();
    bool changed = false;
    for (int i = 0; i < nj_ && iter < settings_.maxLockIterations; ++i) {
      if (locked_[static_cast<std::size_t>(i)]) continue;
      const double rate = v_(6 + i);
      double lo = 0.0, hi = 0.0;
      limitRates(model, jointCommand, i, dt, lo, hi);
      if (rate > hi || rate < lo) {
        // A joint that would run into its range's margin faster than the velocity damper allows
        // is held at the damper's rate (rate 0 at the margin) and the others re-solved.
        locked_[static_cast<std::size_t>(i)] = 2;
        fixed_(6 + i) = rate > hi ? hi : lo;
        anyFixed_ = anyFixed_ || fixed_(6 + i) != 0.0;
        if (fixed_(6 + i) == 0.0) locked_[static_cast<std::size_t>(i)] = 1;
        ++lockedCount;
        changed = true;
      } else if (perJoint && std::abs(rate) > rateLimits_(i)) {
        // A joint beyond its own rate limit is held at the limit and the other joints re-solved
        // with its motion given (saturation in the null space: the tasks' other joints make up
        // for it).
        locked_[static_cast<std::size_t>(i)] = 2;
        fixed_(6 + i) = std::copysign(rateLimits_(i), rate);
        anyFixed_ = true;
        ++saturatedCount;
        changed = true;
      }
    }
    if (!changed) break;
  }
  // The re-solves move the free joints: one that would now run into its range (possible only if
  // the iterations ran out) moves at the damper's rate.
  for (int i = 0; i < nj_; ++i) {
    double lo = 0.0, hi = 0.0;
    limitRates(model, jointCommand, i, dt, lo, hi);
    const double rate = v_(6 + i);
    if (rate > hi || rate < lo) {
      v_(6 + i) = std::clamp(rate, lo, hi);
      if (!locked_[static_cast<std::size_t>(i)]) ++lockedCount;
    }
  }
  errors_.lockedJoints = lockedCount;
  errors_.rateSaturatedJoints = saturatedCount;
  // Bound every rate (by maxJointRate, and by its own limit if the re-solves ran out) by scaling
  // the whole solution, which keeps the tasks' directions.
  double scale = 1.0;
  for (int i = 0; i < nj_; ++i) {
    double bound = settings_.maxJointRate;
    if (perJoint) bound = std::min(bound, rateLimits_(i));
    const double rate = std::abs(v_(6 + i));
    if (rate * scale > bound) scale = bound / rate;
  }
  if (scale < 1.0) v_ *= scale;
  if (settings_.jointAccelerationLimit > 0.0) {
    const double step = settings_.jointAccelerationLimit * dt;
    for (int i = 0; i < nj_; ++i) {
      double lo = 0.0, hi = 0.0;
      limitRates(model, jointCommand, i, dt, lo, hi);
      const double last = lastRates_(i);
      v_(6 + i) = std::clamp(std::clamp(v_(6 + i), last - step, last + step), lo, hi);
    }
  }
  lastRates_ = v_.tail(nj_);
  return v_;
}

void WholeBodyIk::setSettings(const IkSettings& s) {
  if (!(s.jointAccelerationLimit >= 0.0) || !std::isfinite(s.jointAccelerationLimit))
    throw std::invalid_argument("WholeBodyIk: jointAccelerationLimit must be finite and >= 0");
  settings_ = s;
}

void WholeBodyIk::resetRates(const Eigen::VectorXd& rates) {
  if (rates.size() == 0) {
    lastRates_.setZero();
    return;
  }
  if (rates.size() != nj_) throw std::invalid_argument("WholeBodyIk::resetRates: size");
  lastRates_ = rates;
}

}  // namespace wos::control
