#pragma once
// Simulated on-line walking for the sensor-based planner tests: the world is a fully known
// ground-truth map; the robot's map M_z^j holds only the cells it has "seen" (within a radius of
// its stance, no occlusion). Each invocation plans from the next stance, the robot executes step
// 1 of the plan, sees more, and the planner is invoked again (Sec. 4.1's loop without dynamics).

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "plan_checker.hpp"
#include "wos/planning/sensor_based_planner.hpp"

namespace wos::planning::ptest {

/// A copy of `truth` with every cell unknown.
inline ElevationMap unknownLike(const ElevationMap& truth) {
  ElevationMap m = truth;
  m.elevationLayer().setConstant(ElevationMap::kUnknown);
  return m;
}

/// Copies into `seen` the cells of `truth` whose centre lies within `radius` of `c` [m].
inline void reveal(ElevationMap& seen, const ElevationMap& truth, const Vec2& c, double radius) {
  const CellIndex lo = truth.index(c - Vec2(radius, radius));
  const CellIndex hi = truth.index(c + Vec2(radius, radius));
  for (int ix = std::max(0, lo.ix); ix <= std::min(truth.cellsX() - 1, hi.ix); ++ix)
    for (int iy = std::max(0, lo.iy); iy <= std::min(truth.cellsY() - 1, hi.iy); ++iy)
      if ((truth.center({ix, iy}) - c).norm() <= radius) seen.set({ix, iy}, truth.at({ix, iy}));
}

/// Parameters for the independent checker on the ground truth: R1 with the z-bar tolerance.
inline PlannerParameters truthCheckParameters(PlannerParameters p, const SensorPlannerSettings& s) {
  p.heightTolerance = s.heightTolerance;
  return p;
}

/// The result of a simulated walk.
struct WalkResult {
  bool reached = false;                 ///< the support foot ended in G
  int invocations = 0;                  ///< replan() calls
  int executedSteps = 0;                ///< steps taken
  std::vector<PlannerStatus> outcomes;  ///< one per invocation
  std::string failure;                  ///< first problem found ("" if none)
  std::string trace;                    ///< one line per invocation, for diagnosing a failure
  double maxInitializeSeconds = 0;      ///< largest InitializeTree + UpdateTree time [s]
  double meanPlanningSeconds = 0;       ///< mean replan() time [s]
  std::size_t maxTreeSize = 0;          ///< largest |T|
  int recoveries = 0;                   ///< invocations run until a subgoal exists (Fig. 17)
};

/// Cap of a recovery invocation's "unlimited" budget [iterations].
inline constexpr std::uint64_t kRecoveryIterations = 200000;

/// Walks from `start` until the support foot is in `goal` (or `maxInvocations`): at most one step
/// per invocation; every executed step is re-checked on `truth`; validate() after every call.
inline WalkResult simulateWalk(SensorBasedFootstepPlanner& planner, const ElevationMap& truth,
                               Stance start, const GoalRegion& goal, const FootGeometry& foot,
                               double revealRadius, std::uint64_t iterations, int maxInvocations) {
  WalkResult r;
  struct Mean {  // turns the sum of planning times into a mean on every exit
    WalkResult& r;
    ~Mean() {
      if (r.invocations > 0) r.meanPlanningSeconds /= r.invocations;
    }
  } mean{r};
  ElevationMap seen = unknownLike(truth);
  reveal(seen, truth, start.midpoint().head<2>(), revealRadius);
  const PlannerParameters truthParams =
      truthCheckParameters(planner.parameters(), planner.settings());
  Stance s = start;
  for (int j = 0; j < maxInvocations; ++j) {
    if (goal.contains(s.support.xy())) {
      r.reached = true;
      return r;
    }
    const auto map = std::make_shared<const ElevationMap>(seen);
    PlannerStatus o = planner.replan(s, goal, map, foot, iterationBudget(iterations));
    if (!planner.plan() || planner.plan()->steps.empty()) {
      // Fig. 17: the robot has reached its last subgoal and stands; the planner runs until a new
      // subgoal exists (capped, so that a test cannot hang).
      ++r.recoveries;
      o = planner.replan(s, goal, map, foot,
                         planner.subgoalFound() || iterationBudget(kRecoveryIterations));
    }
    ++r.invocations;
    r.outcomes.push_back(o);
    const ReplanStatistics& st = planner.statistics();
    r.maxInitializeSeconds = std::max(r.maxInitializeSeconds, st.initializeSeconds);
    r.meanPlanningSeconds += st.planningSeconds;
    r.maxTreeSize = std::max(r.maxTreeSize, st.treeSize);
    r.trace += std::to_string(j + 1) + " " + toString(o) + " at (" +
               std::to_string(s.support.position.x()) + ", " +
               std::to_string(s.support.position.y()) + ") steps " + std::to_string(st.planSteps) +
               " tree " + std::to_string(st.treeSize) + " reused " +
               std::to_string(st.reusedVertices) + " removed " +
               std::to_string(st.removedVertices) + " fron " + std::to_string(st.frontierVertices) +
               " cost " + std::to_string(st.bestCost) + "\n";
    const std::string v = planner.validate();
    if (!v.empty()) {
      r.failure = "invocation " + std::to_string(j + 1) + ": validate: " + v;
      return r;
    }
    if (j > 0 && planner.statistics().reusedVertices == 0) {
      r.failure = "invocation " + std::to_string(j + 1) + ": no vertex reused";
      return r;
    }
    const auto& plan = planner.plan();
    if (!plan || plan->steps.empty()) {
      const PlannerStatistics e = planner.expander().statistics();
      r.failure = "invocation " + std::to_string(j + 1) + ": no step to take (" + toString(o) +
                  "; " + std::to_string(e.iterations) + " iterations, rejected R1 " +
                  std::to_string(e.rejectedR1) + ", R2 " + std::to_string(e.rejectedR2) +
                  ", swing " + std::to_string(e.rejectedSwing) + ", body " +
                  std::to_string(e.rejectedBody) + ")";
      const FootstepTree& t = planner.tree();
      Vec2 lo = t.vertex(t.root()).support.xy(), hi = lo;
      for (std::size_t i = 0; i < t.idCount(); ++i)
        if (t.vertex(static_cast<VertexId>(i)).alive) {
          lo = lo.cwiseMin(t.vertex(static_cast<VertexId>(i)).support.xy());
          hi = hi.cwiseMax(t.vertex(static_cast<VertexId>(i)).support.xy());
        }
      r.failure += " tree spans x [" + std::to_string(lo.x()) + ", " + std::to_string(hi.x()) +
                   "] y [" + std::to_string(lo.y()) + ", " + std::to_string(hi.y()) + "]";
      return r;
    }
    // Execute step 1 and check it on the ground truth.
    FootstepPlan step;
    step.footsteps = {plan->footsteps[0], plan->footsteps[1], plan->footsteps[2]};
    step.steps = {plan->steps[0]};
    const auto bad = checkPlan(truth, truthParams, foot, step);
    if (!bad.empty()) {
      r.failure = "invocation " + std::to_string(j + 1) + ": executed step: " + bad.front();
      return r;
    }
    ++r.executedSteps;
    s = {plan->footsteps[1], plan->footsteps[2]};
    reveal(seen, truth, s.midpoint().head<2>(), revealRadius);
  }
  r.reached = goal.contains(s.support.xy());
  return r;
}

}  // namespace wos::planning::ptest
