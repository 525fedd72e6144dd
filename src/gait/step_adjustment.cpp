#include "wos/gait/step_adjustment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace wos::gait {

std::string StepAdjustmentSettings::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (bad(trigger)) return "trigger must be finite and >= 0";
  if (bad(ankleShare) || ankleShare > 1.0) return "ankleShare must lie in [0, 1]";
  if (bad(minRemaining)) return "minRemaining must be finite and >= 0";
  if (bad(maxShift)) return "maxShift must be finite and >= 0";
  if (bad(minUpdate)) return "minUpdate must be finite and >= 0";
  if (bad(reachBack) || bad(reachForward)) return "the reach must be finite and >= 0";
  if (bad(minWidth) || bad(maxWidth) || minWidth > maxWidth)
    return "the widths must be finite, >= 0 and minWidth <= maxWidth";
  if (searchSteps < 1) return "searchSteps must be >= 1";
  if (bad(minSwingLeft) || !(timingStep > 0.0) || !std::isfinite(timingStep))
    return "minSwingLeft must be finite and >= 0, timingStep finite and > 0";
  if (!(maxSpeedUp >= 1.0) || !std::isfinite(maxSpeedUp))
    return "maxSpeedUp must be finite and >= 1";
  if (bad(captureTolerance)) return "captureTolerance must be finite and >= 0";
  if (bad(maxDelay)) return "maxDelay must be finite and >= 0";
  return {};
}

Vec2 landingShiftForDcmError(const Vec2& dcmError, double remaining, double dwell, double eta) {
  // e = e^{-eta tau} (1 - e^{-eta T_d}) Delta (file comment).
  const double stay = 1.0 - std::exp(-eta * std::max(dwell, 0.0));
  if (stay <= 1e-9) return Vec2::Zero();
  return dcmError * std::exp(eta * std::max(remaining, 0.0)) / stay;
}

namespace {

// The support sole's frame: x forward, y toward the swing foot's side (`landing`'s foot).
// Offsets from the support foot, in the world and in that frame.
struct SupportFrame {
  Vec2 origin;
  double c, sn, side;
  SupportFrame(const Footstep& support, const Footstep& landing)
      : origin(support.position.head<2>()),
        c(std::cos(support.theta)),
        sn(std::sin(support.theta)),
        side(landing.foot == Foot::Left ? 1.0 : -1.0) {}
  Vec2 toLocal(const Vec2& d) const {
    return Vec2(c * d.x() + sn * d.y(), side * (-sn * d.x() + c * d.y()));
  }
  Vec2 toWorld(const Vec2& q) const {
    return Vec2(c * q.x() - sn * side * q.y(), sn * q.x() + c * side * q.y());
  }
};

// The reach in the support frame, widened to hold the planned landing `planned` (local) itself
// (the planner's own bounds may be wider): lower and upper corners.
void reachBox(const Vec2& planned, const StepAdjustmentSettings& s, Vec2& lo, Vec2& hi) {
  lo = Vec2(std::min(-s.reachBack, planned.x()), std::min(s.minWidth, planned.y()));
  hi = Vec2(std::max(s.reachForward, planned.x()), std::max(s.maxWidth, planned.y()));
}

}  // namespace

bool landingInReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                    const StepAdjustmentSettings& s) {
  const SupportFrame f(support, landing);
  const Vec2 planned = landing.position.head<2>();
  Vec2 lo, hi;
  reachBox(f.toLocal(planned - f.origin), s, lo, hi);
  const Vec2 moved = f.toLocal(planned + shift - f.origin);
  return moved.x() >= lo.x() && moved.x() <= hi.x() && moved.y() >= lo.y() && moved.y() <= hi.y();
}

Vec2 clampToReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                  const StepAdjustmentSettings& s) {
  const SupportFrame f(support, landing);
  const Vec2 d0 = landing.position.head<2>() - f.origin;
  Vec2 lo, hi;
  reachBox(f.toLocal(d0), s, lo, hi);
  const Vec2 moved = f.toLocal(d0 + shift).cwiseMax(lo).cwiseMin(hi);
  return f.toWorld(moved) - d0;
}

}  // namespace wos::gait
