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
  return {};
}

Vec2 landingShiftForDcmError(const Vec2& dcmError, double remaining, double dwell, double eta) {
  // e = e^{-eta tau} (1 - e^{-eta T_d}) Delta (file comment).
  const double stay = 1.0 - std::exp(-eta * std::max(dwell, 0.0));
  if (stay <= 1e-9) return Vec2::Zero();
  return dcmError * std::exp(eta * std::max(remaining, 0.0)) / stay;
}

bool landingInReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                    const StepAdjustmentSettings& s) {
  const double c = std::cos(support.theta), sn = std::sin(support.theta);
  // The landing relative to the support foot, x forward, y toward the swing foot's side.
  const auto local = [&](const Vec2& p) {
    const Vec2 d = p - support.position.head<2>();
    const double y = -sn * d.x() + c * d.y();
    return Vec2(c * d.x() + sn * d.y(), landing.foot == Foot::Left ? y : -y);
  };
  const Vec2 planned = local(landing.position.head<2>());
  const Vec2 moved = local(landing.position.head<2>() + shift);
  // The reach, widened to hold the planned landing (the planner's own bounds may be wider).
  return moved.x() >= std::min(-s.reachBack, planned.x()) &&
         moved.x() <= std::max(s.reachForward, planned.x()) &&
         moved.y() >= std::min(s.minWidth, planned.y()) &&
         moved.y() <= std::max(s.maxWidth, planned.y());
}

Vec2 clampToReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                  const StepAdjustmentSettings& s) {
  const double c = std::cos(support.theta), sn = std::sin(support.theta);
  const double side = landing.foot == Foot::Left ? 1.0 : -1.0;
  const Vec2 d0 = landing.position.head<2>() - support.position.head<2>();
  const Vec2 p0(c * d0.x() + sn * d0.y(), side * (-sn * d0.x() + c * d0.y()));
  const Vec2 d = d0 + shift;
  Vec2 p(c * d.x() + sn * d.y(), side * (-sn * d.x() + c * d.y()));
  p.x() = std::clamp(p.x(), std::min(-s.reachBack, p0.x()), std::max(s.reachForward, p0.x()));
  p.y() = std::clamp(p.y(), std::min(s.minWidth, p0.y()), std::max(s.maxWidth, p0.y()));
  // Back to the world: d = R (x, side y).
  const Vec2 back(c * p.x() - sn * side * p.y(), sn * p.x() + c * side * p.y());
  return back - d0;
}

}  // namespace wos::gait
