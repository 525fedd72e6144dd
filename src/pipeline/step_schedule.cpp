#include "wos/pipeline/step_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wos::pipeline {

StepSchedule StepSchedule::atStance(const FootstepPlan& plan, double firstStepTime) {
  if (plan.footsteps.size() < 2) throw std::invalid_argument("step schedule: plan has no stance");
  StepSchedule s;
  for (std::size_t i = 0; i < 2; ++i) {
    const Footstep& f = plan.footsteps[i];
    s.anchor[side(f.foot)] = f;
  }
  s.nextStepStart = firstStepTime + plan.startTime(1);
  return s;
}

void StepSchedule::touchDown(const Footstep& landed) {
  anchor[side(swing.from.foot)] = landed;
  swinging = false;
}

bool StepSchedule::liftOff(double t, const FootstepPlan& plan,
                           const std::vector<SwingHeightProfile>& profiles, double firstStepTime,
                           double timeShift) {
  if (swinging || nextStep >= plan.stepCount() || !(t >= nextStepStart - kEventTolerance)) {
    return false;
  }
  // Lift-off of step j = nextStep: its trajectory starts from the foot's anchor.
  swing = plan.steps[nextStep];
  const Footstep& a = anchor[side(swing.from.foot)];
  swing.from.position = a.position;
  swing.from.theta = a.theta;
  swingStart = nextStepStart;
  profile = profileOf(profiles, nextStep);
  shiftFrom.setZero();
  shiftRateFrom.setZero();
  shiftTo.setZero();
  shiftStart = shiftEnd = swingStart;
  warpStart = swingStart;
  warpLocal = 0.0;
  warpRate = 1.0;
  ++nextStep;
  nextStepStart = firstStepTime + timeShift + plan.startTime(nextStep + 1);
  swinging = true;
  return true;
}

void StepSchedule::landingShiftAt(double t, Vec2& shift, Vec2& rate) const {
  const double T = shiftEnd - shiftStart, s = t - shiftStart;
  if (!(T > 0.0) || s >= T) {
    shift = shiftTo;
    rate.setZero();
    return;
  }
  if (s <= 0.0) {
    shift = shiftFrom;
    rate = shiftRateFrom;
    return;
  }
  // Quintic from (p0, v0, 0) to (p1, 0, 0) over T: p0 + v0 s + a3 s^3 + a4 s^4 + a5 s^5.
  const Vec2 h = shiftTo - shiftFrom, v0T = shiftRateFrom * T;
  const Vec2 a3 = (20.0 * h - 12.0 * v0T) / (2.0 * T * T * T);
  const Vec2 a4 = (-30.0 * h + 16.0 * v0T) / (2.0 * T * T * T * T);
  const Vec2 a5 = (12.0 * h - 6.0 * v0T) / (2.0 * T * T * T * T * T);
  shift = shiftFrom + shiftRateFrom * s + s * s * s * (a3 + s * (a4 + s * a5));
  rate = shiftRateFrom + s * s * (3.0 * a3 + s * (4.0 * a4 + s * 5.0 * a5));
}

void StepSchedule::advanceTouchdown(double t, double touchdown) {
  const double planned = touchdownTime();
  if (!swinging || !(touchdown > t) || touchdown >= planned) return;
  retimeTouchdown(t, touchdown);
}

void StepSchedule::delayTouchdown(double t, double touchdown) {
  const double planned = touchdownTime();
  if (!swinging || !std::isfinite(touchdown) || touchdown <= planned || planned <= t) return;
  retimeTouchdown(t, touchdown);
}

void StepSchedule::retimeTouchdown(double t, double touchdown) {
  const double planned = touchdownTime();
  const double local = swingTime(t);
  warpStart = t;
  warpLocal = local;
  warpRate = (swing.singleSupportDuration - local) / (touchdown - t);
  nextStepStart -= planned - touchdown;
}

void StepSchedule::shiftLanding(double t, const Vec2& shift, double end) {
  Vec2 now, rate;
  landingShiftAt(t, now, rate);
  shiftFrom = now;
  shiftRateFrom = rate;
  shiftTo = shift;
  shiftStart = t;
  shiftEnd = std::max(end, t);
}

const control::FootReference* StepSchedule::footReferences(double t,
                                                           control::IkReference& ref) const {
  const control::FootReference* swingReference = nullptr;
  control::FootReference* feet[2] = {&ref.left, &ref.right};
  for (std::size_t i = 0; i < 2; ++i) {
    const Foot foot = i == 0 ? Foot::Left : Foot::Right;
    control::FootReference& f = *feet[i];
    if (swinging && swing.from.foot == foot) {
      // The swing foot follows the plan's trajectory phi^j, re-based to lift off from where the
      // foot stands and to land on the planned footstep f^(j+2).
      const double local = swingTime(t);
      const SwingSample sample = swing.at(local);
      f.inContact = false;
      f.position = sample.position;
      f.yaw = sample.theta;
      f.velocity = warpRate * sample.velocity;
      f.yawRate = warpRate * sample.thetaRate;
      if (profile != nullptr) {
        const double T = swing.singleSupportDuration;
        const double tauSwing = std::clamp(local / T, 0.0, 1.0);
        f.position.z() = profile->height(tauSwing);
        f.velocity.z() = warpRate * profile->rate(tauSwing) / T;
      }
      Vec2 shift, rate;
      landingShiftAt(t, shift, rate);
      f.position.head<2>() += shift;
      f.velocity.head<2>() += rate;
      swingReference = &f;
      continue;
    }
    // A foot on the ground holds its anchor.
    const Footstep& a = anchor[i];
    f.position = a.position;
    f.yaw = a.theta;
    f.velocity.setZero();
    f.yawRate = 0.0;
    f.inContact = true;
  }
  return swingReference;
}

}  // namespace wos::pipeline
