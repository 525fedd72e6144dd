#include "wos/core/footstep_plan.hpp"

#include <cmath>
#include <string>

namespace wos {

double FootstepPlan::startTime(std::size_t j) const {
  double t = 0.0;
  for (std::size_t k = 1; k < j && k <= steps.size(); ++k) t += steps[k - 1].duration();
  return t;
}

double FootstepPlan::duration() const {
  return startTime(steps.size() + 1);
}

std::string FootstepPlan::validate() const {
  if (footsteps.size() < 2) return "a plan needs at least the initial stance (2 footsteps)";
  if (steps.size() + 2 != footsteps.size())
    return "expected " + std::to_string(footsteps.size() - 2) + " steps for " +
           std::to_string(footsteps.size()) + " footsteps, got " + std::to_string(steps.size());
  for (std::size_t i = 0; i < footsteps.size(); ++i) {
    const Footstep& f = footsteps[i];
    if (!f.position.allFinite() || !std::isfinite(f.theta))
      return "footstep " + std::to_string(i + 1) + " is not finite";
    if (f.position.cwiseAbs().maxCoeff() > kMaxCoordinate)
      return "footstep " + std::to_string(i + 1) + " lies more than 10 km from the origin";
    if (i > 0 && footsteps[i - 1].foot == f.foot)
      return "footsteps " + std::to_string(i) + " and " + std::to_string(i + 1) +
             " belong to the same foot";
  }
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const SwingTrajectory& s = steps[j];
    const auto same = [](const Footstep& a, const Footstep& b) {
      return a.foot == b.foot && (a.position - b.position).norm() < 1e-9 &&
             std::abs(a.theta - b.theta) < 1e-9;
    };
    if (!same(s.from, footsteps[j]) || !same(s.to, footsteps[j + 2]))
      return "step " + std::to_string(j + 1) + " does not join footsteps " + std::to_string(j + 1) +
             " and " + std::to_string(j + 3);
    if (!(s.singleSupportDuration > 0) || !(s.doubleSupportDuration >= 0) ||
        !std::isfinite(s.apexHeight))
      return "step " + std::to_string(j + 1) + " has invalid timing or apex height";
    if (s.singleSupportDuration > kMaxPhaseDuration || s.doubleSupportDuration > kMaxPhaseDuration)
      return "step " + std::to_string(j + 1) + " has a support phase longer than 10 s";
    if (s.apexHeight < 0.0 || s.apexHeight > kMaxApexHeight)
      return "step " + std::to_string(j + 1) + " has an apex height outside [0, 1] m";
  }
  if (steps.size() > kMaxSteps) return "more than 10,000 steps";
  double total = 0.0;
  for (const SwingTrajectory& s : steps) total += s.duration();
  if (total > kMaxDuration) return "the steps last more than an hour";
  return {};
}

}  // namespace wos
