#include "wos/gait/gait_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wos/core/angles.hpp"

namespace wos::gait {

namespace {

constexpr double kTimeEps = 1e-9;  // [s]

qp::QpDims dimsFor(const GaitParams& p) {
  const int c = p.horizon;
  return {3 * c, 1, 3, GaitGenerator::kRowsPerStage * c, 2};
}

qp::QpSettings settingsFor(const GaitParams& p) {
  qp::QpSettings s;
  s.maxIterations = p.maxSolverIterations;
  return s;
}

const GaitParams& checked(const GaitParams& p) {
  const std::string err = p.validate();
  if (!err.empty()) throw std::invalid_argument("GaitParams: " + err);
  return p;
}

void checkPlan(const FootstepPlan& plan) {
  const std::string err = plan.validate();
  if (!err.empty()) throw std::invalid_argument("FootstepPlan: " + err);
}

SwingSample restAt(const Footstep& f) {
  SwingSample s;
  s.position = f.position;
  s.theta = f.theta;
  return s;
}

}  // namespace

GaitGenerator::GaitGenerator(const FootstepPlan& plan, const GaitParams& params)
    : params_(checked(params)),
      vmax_(wos::gait::zmpVelocityLimit(params_)),
      stability_(params_.eta, params_.delta, params_.horizon),
      box_(2 * static_cast<std::size_t>(params_.planCapacity) + 8),
      qp_(dimsFor(params_)),
      solver_(dimsFor(params_), settingsFor(params_)),
      sol_(dimsFor(params_)),
      shifted_(static_cast<std::size_t>(kRowsPerStage * params_.horizon), qp::RowState::Inactive),
      previous_(Eigen::VectorXd::Zero(3 * params_.horizon)) {
  checkPlan(plan);
  steps_.reserve(static_cast<std::size_t>(params_.planCapacity));
  const int c = params_.horizon;
  const double d2 = 1.0 / (params_.delta * params_.delta);

  // Hessian: per axis, (1/delta^2) sum (z_i - z_{i-1})^2 + beta sum z_i^2, i.e. tridiagonal.
  for (int a = 0; a < 3; ++a)
    for (int i = 1; i <= c; ++i) {
      qp_.setHessian(column(a, i), column(a, i), (i < c ? 2.0 : 1.0) * d2 + params_.beta);
      if (i > 1) qp_.setHessian(column(a, i), column(a, i - 1), -d2);
    }
  // Stability rows (Eq. 14): one dense row per axis, supported on that axis' columns.
  for (int a = 0; a < 3; ++a) {
    for (int i = 1; i <= c; ++i) qp_.eqMatrix()(a, column(a, i)) = stability_.weights()(i);
    qp_.setEqSupport(a, column(a, 1), column(a, c) + 1);
  }
  // ZMP velocity rows (Eq. 16) for i >= 2: |z_i - z_{i-1}| <= delta v_max (constant).
  const double dv = params_.delta * vmax_;
  for (int i = 2; i <= c; ++i)
    for (int a = 0; a < 3; ++a)
      qp_.setRow(kRowsPerStage * (i - 1) + a, column(a, i), 1.0, column(a, i - 1), -1.0, -dv, dv);

  // Static equilibrium over the initial stance; the box rests there, then slides to f^2.
  initialStance_ = {plan.footsteps[0], plan.footsteps[1]};
  const BoxPose mid = boxPoseBetween(plan.footsteps[0], plan.footsteps[1]);
  box_.reset(mid, 0.0);
  box_.holdUntil(params_.initialHold);
  firstStepTime_ = params_.initialHold;
  if (plan.stepCount() > 0) {
    firstStepTime_ += params_.initialShift;
    box_.slideTo(boxPoseOf(plan.footsteps[1]), firstStepTime_);
    appendPlan(plan, firstStepTime_);
  }
  state_.zmp = mid.center;
  state_.com = mid.center + restOffset(params_.eta);
  state_.comVel.setZero();
}

void GaitGenerator::appendPlan(const FootstepPlan& plan, double start) {
  const std::size_t n = plan.stepCount();
  if (n == 0) {
    appendRest(plan, start);
    return;
  }
  const std::size_t first = steps_.size();
  for (std::size_t j = 0; j < n; ++j)
    steps_.push_back({plan.steps[j], plan.footsteps[j + 1], start + plan.startTime(j + 1)});
  appendBox(first);
}

void GaitGenerator::appendRest(const FootstepPlan& plan, double start) {
  const BoxPose rest = boxPoseBetween(plan.footsteps[0], plan.footsteps[1]);
  const BoxPose at = box_.at(start);
  if ((at.center - rest.center).norm() < 1e-6 || steps_.empty()) {
    box_.slideTo(rest, start + params_.initialShift);  // already over the stance
    return;
  }
  // The box was led on to a foot F for the next step. It rests on F's sole at a hold point P for
  // initialHold, then slides to the midpoint M. Known during the single support, P is F's centre
  // (the DCM is led there in time). Known later, the DCM xi may already be past F's centre, out
  // of the box's reach; P is then where the conjectured ZMP of Eq. (15), F until the box is on its
  // way to P, then P, then M, has xi as its capture point, within F's sole less the box.
  const TimedStep& last = steps_.back();
  BoxPose hold = at;
  double reach = 0.0;  // time the box takes from F to P [s]
  const double t = time(), eta = params_.eta;
  if (t >= last.start + last.swing.singleSupportDuration - kTimeEps) {
    const Vec2 f = at.center.head<2>(), m = rest.center.head<2>();
    const Vec2 xi = divergentComponent(state_, eta).head<2>();
    const double c = std::cos(at.yaw), sn = std::sin(at.yaw);
    const Vec2 ax(c, sn), ay(-sn, c);
    const double margin = 0.01;  // [m]
    const double along =
        std::max(0.0, 0.5 * (params_.footprint.length - params_.boxSize.x()) - margin);
    const double across =
        std::max(0.0, 0.5 * (params_.footprint.width - params_.boxSize.y()) - margin);
    // xi = B + e^{-eta u} [(1 - e^{-eta r/2}) F + (e^{-eta r/2} - e^{-eta H}) P + e^{-eta H} M],
    // u = start - t, r the time from F to P, H the hold, B the box's share before start.
    const double u = start - t;
    const Vec2 before =
        box_.tailIntegral(t, t, eta).head<2>() - std::exp(-eta * u) * f;  // box at F from start
    const Vec2 target = (xi - before) * std::exp(eta * u);
    Vec2 p = f;
    for (int it = 0; it < 3; ++it) {
      const double wf = 1.0 - std::exp(-eta * 0.5 * reach);
      const double wm = std::exp(-eta * std::max(reach, params_.initialHold));
      const double wp = std::max(1e-3, 1.0 - wf - wm);
      const Vec2 want = (target - wf * f - wm * m) / wp;
      const double x = std::clamp((want - f).dot(ax), -along, along);
      const double y = std::clamp((want - f).dot(ay), -across, across);
      p = f + x * ax + y * ay;
      reach = std::max(0.1, (p - f).norm() / (0.5 * vmax_));
    }
    if ((p - f).norm() > 1e-4) {
      hold.center.head<2>() = p;
      box_.slideTo(hold, start + reach);
    }
  }
  box_.holdUntil(start + std::max(reach, params_.initialHold));
  box_.slideTo(rest, start + std::max(reach, params_.initialHold) + params_.initialShift);
}

void GaitGenerator::appendBox(std::size_t first) {
  for (std::size_t j = first; j < steps_.size(); ++j) {
    const TimedStep& s = steps_[j];
    const SwingTrajectory& phi = s.swing;
    // Eqs. (17)-(18): at the support foot during single support, sliding to the next support
    // foot during double support; after the last step, to the middle of the final stance.
    box_.slideTo(boxPoseOf(s.support), s.start);
    box_.holdUntil(s.start + phi.singleSupportDuration);
    const bool last = j + 1 == steps_.size();
    const BoxPose target = last ? boxPoseBetween(s.support, phi.to) : boxPoseOf(phi.to);
    double ds = phi.doubleSupportDuration;
    if (last && ds <= 0.0) ds = params_.initialShift;
    box_.slideTo(target, s.start + phi.singleSupportDuration + ds);
  }
}

bool GaitGenerator::moveLanding(const Vec3& landing) {
  const TimedStep* s = singleSupportStep();
  if (!s) return false;
  const auto j = static_cast<std::size_t>(s - steps_.data());
  steps_[j].swing.to.position = landing;
  // The next step stands on the landing f^(j+2); the one after lifts off from it.
  if (j + 1 < steps_.size()) steps_[j + 1].support.position = landing;
  if (j + 2 < steps_.size()) steps_[j + 2].swing.from.position = landing;
  // The box rests on the support foot until the touch-down; from there on it follows the moved
  // footstep (Eqs. 17-18).
  box_.truncate(steps_[j].start + steps_[j].swing.singleSupportDuration);
  appendBox(j);
  return true;
}

bool GaitGenerator::advanceTouchdown(double touchdown) {
  const TimedStep* s = singleSupportStep();
  if (!s) return false;
  const double planned = s->start + s->swing.singleSupportDuration;
  if (!(touchdown > time()) || touchdown >= planned) return touchdown == planned;
  return retimeTouchdown(touchdown);
}

bool GaitGenerator::delayTouchdown(double touchdown) {
  const TimedStep* s = singleSupportStep();
  if (!s) return false;
  const double planned = s->start + s->swing.singleSupportDuration;
  if (!std::isfinite(touchdown) || touchdown <= planned) return touchdown == planned;
  return retimeTouchdown(touchdown);
}

bool GaitGenerator::retimeTouchdown(double touchdown) {
  const TimedStep* s = singleSupportStep();
  const auto j = static_cast<std::size_t>(s - steps_.data());
  const double later = touchdown - (s->start + s->swing.singleSupportDuration);
  steps_[j].swing.singleSupportDuration += later;
  for (std::size_t k = j + 1; k < steps_.size(); ++k) steps_[k].start += later;
  // The box rests on the support foot until the earlier of the two touch-downs either way; from
  // there on it follows the new timing (a longer rest extends the hold: no new segment).
  box_.truncate(std::min(touchdown, touchdown - later));
  appendBox(j);
  return true;
}

void GaitGenerator::resetCom(const Vec2& com, const Vec2& comVel) {
  state_.com.head<2>() = com;
  state_.comVel.head<2>() = comVel;
}

void GaitGenerator::replacePlan(const FootstepPlan& plan, double startTime) {
  checkPlan(plan);
  if (startTime < time() - kTimeEps)
    throw std::invalid_argument("GaitGenerator::replacePlan: start time in the past");
  // Keep the steps that begin before startTime; forget those long finished.
  auto firstReplaced = std::find_if(steps_.begin(), steps_.end(), [&](const TimedStep& s) {
    return s.start >= startTime - kTimeEps;
  });
  steps_.erase(firstReplaced, steps_.end());
  const double horizonOfPast = time() - 1.0;
  std::size_t stale = 0;
  while (stale + 1 < steps_.size() &&
         steps_[stale].start + steps_[stale].swing.duration() < horizonOfPast)
    ++stale;
  steps_.erase(steps_.begin(), steps_.begin() + static_cast<long>(stale));
  // A plan whose first support is not where the box stands at startTime (the robot came to rest
  // over a stance, Fig. 17): the box slides there during the initialShift before startTime
  // instead of jumping.
  const BoxPose firstSupport = plan.stepCount() > 0 ? boxPoseOf(plan.footsteps[1]) : BoxPose{};
  const bool shift = plan.stepCount() > 0 &&
                     (box_.at(startTime).center - firstSupport.center).norm() > 1e-6 &&
                     startTime - params_.initialShift >= time() - kTimeEps;
  box_.truncate(shift ? startTime - params_.initialShift : startTime);
  if (shift) box_.slideTo(firstSupport, startTime);
  box_.forgetBefore(horizonOfPast);
  appendPlan(plan, startTime);
}

const TimedStep* GaitGenerator::stepAt(double t) const {
  const auto it = std::upper_bound(steps_.begin(), steps_.end(), t + kTimeEps,
                                   [](double v, const TimedStep& s) { return v < s.start; });
  if (it == steps_.begin()) return nullptr;
  return &*(it - 1);
}

const TimedStep* GaitGenerator::singleSupportStep() const {
  const double t = time();
  const TimedStep* s = stepAt(t);
  return s && t - s->start < s->swing.singleSupportDuration - kTimeEps ? s : nullptr;
}

ContactSet GaitGenerator::contactsAt(double t) const {
  ContactSet c;
  const TimedStep* s = stepAt(t);
  if (!s) {
    c.feet = {initialStance_.support, initialStance_.swing};
    c.count = 2;
    return c;
  }
  c.feet[0] = s->support;
  c.feet[1] = s->swing.to;
  c.count = t - s->start < s->swing.singleSupportDuration - kTimeEps ? 1 : 2;
  return c;
}

SwingSample GaitGenerator::swingAt(double t, Foot* foot, bool* singleSupport) const {
  const TimedStep* s = stepAt(t);
  if (!s) {
    if (foot) *foot = initialStance_.swing.foot;
    if (singleSupport) *singleSupport = false;
    return restAt(initialStance_.swing);
  }
  if (foot) *foot = s->swing.from.foot;
  const double local = t - s->start;
  if (singleSupport) *singleSupport = local < s->swing.singleSupportDuration - kTimeEps;
  return s->swing.at(std::max(0.0, local));
}

void GaitGenerator::buildQp() {
  const int c = params_.horizon;
  const double dt = params_.delta, tk = time();
  const Vec3& z0 = state_.zmp;
  const Vec3 half = 0.5 * params_.boxSize;
  const double dv = dt * vmax_;
  Eigen::VectorXd& g = qp_.gradient();
  for (int i = 1; i <= c; ++i) {
    const BoxPose m = box_.at(tk + i * dt);
    const double cs = std::cos(m.yaw), sn = std::sin(m.yaw);
    const int r = kRowsPerStage * (i - 1);
    for (int a = 0; a < 3; ++a) g(column(a, i)) = -params_.beta * m.center(a);
    // Eq. (19): -d~/2 <= R^T (p_z - p_mc) <= d~/2, R the yaw rotation of the box.
    const double along = cs * m.center.x() + sn * m.center.y();
    const double across = -sn * m.center.x() + cs * m.center.y();
    qp_.setRow(r + 3, column(0, i), cs, column(1, i), sn, along - half.x(), along + half.x());
    qp_.setRow(r + 4, column(0, i), -sn, column(1, i), cs, across - half.y(), across + half.y());
    qp_.setRow(r + 5, column(2, i), 1.0, m.center.z() - half.z(), m.center.z() + half.z());
  }
  const double d2 = 1.0 / (dt * dt);
  for (int a = 0; a < 3; ++a) {
    g(column(a, 1)) -= d2 * z0(a);
    // Eq. (16) for the first input: |z_1 - z_0| <= delta v_max.
    qp_.setRow(a, column(a, 1), 1.0, z0(a) - dv, z0(a) + dv);
  }
  // Eqs. (14)-(15): the stability constraint with the anticipative tail from the plan.
  const Vec3 pu = divergentComponent(state_, params_.eta);
  const Vec3 tail = box_.tailIntegral(tk + c * dt, tk, params_.eta);
  const Vec3 rest = restOffset(params_.eta);
  for (int a = 0; a < 3; ++a) qp_.eqRhs()(a) = stability_.rhs(pu(a), tail(a), z0(a), rest(a));
}

const GaitSample& GaitGenerator::step() {
  const int c = params_.horizon;
  const double dt = params_.delta, tk = time();
  buildQp();
  // Warm start: the previous active set shifted by one stage (the last stage starts inactive).
  const bool warm = k_ > 0;
  if (warm) {
    const std::size_t shift = kRowsPerStage, rows = shifted_.size();
    for (std::size_t r = 0; r + shift < rows; ++r) shifted_[r] = sol_.active[r + shift];
    for (std::size_t r = rows - shift; r < rows; ++r) shifted_[r] = qp::RowState::Inactive;
    std::copy(shifted_.begin(), shifted_.end(), sol_.active.begin());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const qp::QpStatus status = solver_.solve(qp_, sol_, warm);
  const auto t1 = std::chrono::steady_clock::now();

  Vec3 u = Vec3::Zero();
  if (status == qp::QpStatus::Optimal) {
    for (int a = 0; a < 3; ++a) u(a) = (sol_.x(column(a, 1)) - state_.zmp(a)) / dt;
    previous_ = sol_.x;
    sincePrevious_ = 0;
    havePrevious_ = true;
  } else if (havePrevious_ && sincePrevious_ + 2 <= c) {
    // Fallback: follow the last optimal prediction (it satisfied every constraint then).
    ++sincePrevious_;
    for (int a = 0; a < 3; ++a)
      u(a) = std::clamp((previous_(column(a, sincePrevious_ + 1)) - state_.zmp(a)) / dt, -vmax_,
                        vmax_);
  }

  sample_.t = tk;
  sample_.com = state_.com;
  sample_.comVel = state_.comVel;
  sample_.comAcc = comAcceleration(state_, params_.eta);
  sample_.zmp = state_.zmp;
  sample_.zmpVel = u;
  sample_.box = box_.at(tk);
  sample_.swing = swingAt(tk, &sample_.swingFoot, &sample_.singleSupport);
  sample_.qpStatus = status;
  sample_.qpIterations = sol_.iterations;
  sample_.qpActive = sol_.activeCount;
  sample_.qpSolveTime = std::chrono::duration<double>(t1 - t0).count();

  state_ = integrate(state_, u, params_.eta, dt);
  ++k_;
  return sample_;
}

}  // namespace wos::gait
