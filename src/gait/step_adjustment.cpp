#include "wos/gait/step_adjustment.hpp"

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
  const Vec2 d = landing.position.head<2>() + shift - support.position.head<2>();
  const double c = std::cos(support.theta), sn = std::sin(support.theta);
  const double x = c * d.x() + sn * d.y();
  const double y = -sn * d.x() + c * d.y();
  const double side = landing.foot == Foot::Left ? y : -y;  // toward the swing foot's side
  return x >= -s.reachBack && x <= s.reachForward && side >= s.minWidth && side <= s.maxWidth;
}

}  // namespace wos::gait
