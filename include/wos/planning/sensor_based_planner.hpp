#pragma once
/// @file sensor_based_planner.hpp
/// The sensor-based footstep planner of Sec. 4.3 (Algorithm 2, Procedures 5-6): an anytime
/// version of Algorithm 1 that keeps its tree across invocations. Invocation j takes the stance
/// the robot will be in once the current step ends, reuses the subtree rooted at the vertex
/// nearest to it (InitializeTree), re-checks that subtree on the newest map M_z^j (UpdateTree),
/// expands it (ExpandTree, with footstep heights from DetermineFootstepHeight) and returns the
/// best plan: to G (Eq. 8), else to the best frontier vertex (Eq. 24), else the still-valid part
/// of the previous plan (Fig. 17).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "wos/core/footstep_plan.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/planning/footstep_planner.hpp"

namespace wos::planning {

/// The largest SensorPlannerSettings::landingRepairReach accepted [m].
inline constexpr double kMaxLandingRepairReach = 0.5;

/// Settings of the sensor-based planner that the off-line one does not have (Sec. 4.5 values).
struct SensorPlannerSettings {
  double knownFraction = 0.9;     ///< n-bar: a footprint's height is known if n_k/(n_k+n_u) > this
  double heightTolerance = 0.02;  ///< z-bar: R1 with unknown cells: |z_k - z_sup| <= this [m]
  int maxUpdateDepth = 5;         ///< kappa-bar: UpdateTree recursion stops at this depth
  double kGammaStance = 1.0;      ///< k_gamma of gamma in zeta (Eq. 23) [m/rad]
  /// The landing repair (an extension, docs/online.md): when M_z^j shows the landing of the step
  /// in progress off its ground (InvalidStart), the largest horizontal shift searched for a
  /// landing that holds [m] (0: no repair; at most kMaxLandingRepairReach).
  double landingRepairReach = 0.08;
  /// The repaired landing's margin: the pose shifted by this much more along +-x and +-y must
  /// hold as well, so that cells the camera has not yet seen near an edge matter less [m]
  /// (at most 0.1).
  double landingRepairMargin = 0.02;
  /// The start check's rule for the foot the robot stands on and lifts next (f_swg of the
  /// stance; an extension, docs/online.md): only the middle of its sole, this fraction of its
  /// length and width about its centre, must be on ground within z-bar of its height (no hole,
  /// known cells only). 0.5 keeps the moving box (Eq. 19, 0.05 m) on the tread with 3.75 cm
  /// to spare along the sole; 1: the landing's rule (the whole sole), as until 2026-12-25.
  double standingSoleFraction = 0.5;
};

/// Counters of one invocation.
struct ReplanStatistics {
  int invocation = 0;                ///< j (1 for the first call)
  std::uint64_t iterations = 0;      ///< ExpandTree iterations in this invocation
  std::size_t reusedVertices = 0;    ///< |T^{j+1}| after InitializeTree (extracted subtree)
  std::size_t removedVertices = 0;   ///< vertices removed by UpdateTree
  std::size_t treeSize = 0;          ///< |T^{j+1}| at the end
  std::size_t goalVertices = 0;      ///< |V_goal|
  std::size_t frontierVertices = 0;  ///< |V_fron|
  std::size_t planSteps = 0;         ///< steps of the returned plan
  double bestCost = 0.0;             ///< c(v*) (+ g(v*) for a frontier plan)
  double initializeSeconds = 0.0;    ///< InitializeTree + UpdateTree wall time [s]
  /// Wall time of the FeasibilityChecker precomputation on M_z^j, part of initializeSeconds [s].
  double precomputeSeconds = 0.0;
  double updateSeconds = 0.0;       ///< UpdateTree alone, part of initializeSeconds [s]
  double planningSeconds = 0.0;     ///< whole invocation wall time [s]
  std::uint64_t rejectedR1 = 0;     ///< ExpandTree candidates rejected by R1 (Sec. 4.3 rule)
  std::uint64_t rejectedR2 = 0;     ///< ExpandTree candidates rejected by R2
  std::uint64_t rejectedSwing = 0;  ///< ExpandTree candidates rejected by R3 (swing trajectory)
  std::uint64_t rejectedBody = 0;   ///< ExpandTree candidates rejected by R3 (body volume B)
  std::uint64_t added = 0;          ///< vertices added by ExpandTree
  std::uint64_t adjusted = 0;       ///< candidates moved onto a level (foothold_adjust)
  /// What was returned: ExactSolution, Frontier, KeptValidPart, NoPlan or InvalidStart.
  PlannerStatus outcome = PlannerStatus::NoPlan;
  /// With InvalidStart: why the stance fails on the map (checkStart's reason), and whether a
  /// landing repair was found for it; empty otherwise.
  std::string invalidStart;
};

/// Algorithm 2: the anytime sensor-based footstep planner. Not thread-safe; the on-line loop runs
/// replan() in its own thread while the robot executes the current step.
class SensorBasedFootstepPlanner {
 public:
  /// A planner with the off-line parameters (criterion, catalogue, R1-R3 limits, ...), the on-line
  /// settings and an RNG seed.
  explicit SensorBasedFootstepPlanner(PlannerParameters params = {},
                                      SensorPlannerSettings settings = {}, std::uint64_t seed = 1);
  /// One invocation j (returns ExactSolution, Frontier, KeptValidPart, NoPlan or InvalidStart):
  /// InitializeTree from T^j and the stance `next` = (f_swg^{j+1}, f_sup^{j+1}),
  /// UpdateTree on `map` = M_z^j, ExpandTree until `ptc`, RetrieveBestPlan (Eq. 8 or Eq. 24).
  /// The first call builds the tree from scratch. `foot` is the sole; `sampling` the region where
  /// p_rand is drawn (none: the map's bounds).
  PlannerStatus replan(const Stance& next, const GoalRegion& goal,
                       std::shared_ptr<const ElevationMap> map, const FootGeometry& foot,
                       const PlannerTerminationCondition& ptc,
                       std::optional<Bounds> sampling = std::nullopt);
  /// P^{j+1,*} of the last invocation (starting with next.swing, next.support), if any.
  const std::optional<FootstepPlan>& plan() const;
  /// The statistics of the last invocation.
  const ReplanStatistics& statistics() const;
  /// T^{j+1}.
  const FootstepTree& tree() const;
  /// The parameters.
  const PlannerParameters& parameters() const;
  /// Checks the tree's invariants and that every vertex with known height satisfies R1-R3 on the
  /// last map; "" if sound. Vertices deeper than kappa-bar that UpdateTree did not visit keep the
  /// checks of an older map (Procedure 6) and are checked for the invariants only.
  std::string validate() const;

  /// A termination condition for replan() that stops as soon as a subgoal exists (V_goal or V_fron
  /// not empty): the Fig. 17 recovery, "invoked with an unlimited time budget and terminates as
  /// soon as a new subgoal is found" (Sec. 4.5). Combine it with a cap (`|| iterationBudget(n)`).
  /// It refers to this planner, which must outlive it.
  PlannerTerminationCondition subgoalFound() const;
  /// The Algorithm 1 machinery in use (its statistics() count R1-R3 rejections), for diagnostics.
  const FootstepPlanner& expander() const { return planner_; }
  /// The settings.
  const SensorPlannerSettings& settings() const { return settings_; }
  /// v* of the last invocation that got past the start check (kNoVertex without a plan).
  VertexId bestVertex() const { return best_; }
  /// zeta(v, s) of Eq. (23) between a stance and the stance s, with k_gamma = kGammaStance [m].
  double zeta(const Stance& a, const Stance& b) const;
  /// g(v) of Eq. (24) for a support footstep: an admissible cost-to-go to G (Sec. 4.5 for the
  /// steps criterion; docs/planner.md for the others).
  double costToGo(const Footstep& support) const;
  /// R1 of the given stance on `checker`'s map with the z-bar rule (for s.swing, the foot stood
  /// on, under the middle of its sole: standingSoleFraction): "" if it holds, else why.
  std::string checkStart(const Stance& s, const FeasibilityChecker& checker) const;
  /// The landing repair of a stance `s` that fails checkStart through its support footstep (the
  /// landing of the step in progress) alone: the shortest horizontal shift [m] (cell by cell, at
  /// most landingRepairReach; yaw and height kept) for which that footstep holds checkStart's R1,
  /// also landingRepairMargin further along +-x and +-y, and R2 (Eqs. 1-3) from s.swing; nullopt
  /// if none (or if s.swing fails).
  std::optional<Vec2> repairLanding(const Stance& s, const FeasibilityChecker& checker) const;
  /// The repair computed by the last invocation that returned InvalidStart (nullopt if none was
  /// found or the last invocation got past the start check).
  const std::optional<Vec2>& landingRepair() const { return landingRepair_; }

 private:
  PlannerParameters params_;
  SensorPlannerSettings settings_;
  FootstepPlanner planner_;
  std::optional<FootstepPlan> plan_;
  ReplanStatistics stats_;
  int invocations_ = 0;
  bool hasTree_ = false;
  GoalRegion goal_;
  double stepCostLowerBound_ = 1.0;    // a lower bound of every edge cost l
  VertexId best_ = kNoVertex;          // v* of the last invocation
  std::optional<Vec2> landingRepair_;  // repairLanding() of the last InvalidStart
  std::vector<char> checked_;          // UpdateTree re-checked the vertex on the last map
  std::size_t firstNewId_ = 0;         // ids from here on were added by the last ExpandTree
};

}  // namespace wos::planning
