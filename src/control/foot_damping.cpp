#include "wos/control/foot_damping.hpp"

namespace wos::control {

void FootDamping::updateLoaded(int foot, const Vec2& moment, const Vec2& reference, double dt) {
  const Vec2 rate((moment.x() - reference.x()) / settings_.rollDamping,
                  (moment.y() - reference.y()) / settings_.pitchDamping);
  integrate(foot, rate - offset(foot) / settings_.recoveryTime, dt);
}

void FootDamping::updateFree(int foot, const Vec2& tilt, double dt) {
  integrate(foot, -settings_.levelGain * tilt, dt);
}

void FootDamping::integrate(int foot, const Vec2& rate, double dt) {
  const auto i = static_cast<std::size_t>(foot);
  const Vec2 previous = offset_[i];
  const double m = settings_.maxOffset;
  // Explicit Euler, then the bound; the rate reported is the one actually applied.
  offset_[i] = (previous + dt * rate).cwiseMax(Vec2(-m, -m)).cwiseMin(Vec2(m, m));
  rate_[i] = (offset_[i] - previous) / dt;
}

void FootDamping::reset() {
  for (std::size_t i = 0; i < 2; ++i) {
    offset_[i].setZero();
    rate_[i].setZero();
  }
}

}  // namespace wos::control
