#pragma once
/// @file footstep_planner.hpp
/// The off-line footstep planner of Sec. 3.2 (Algorithm 1, Procedures 1-4): an RRT*-like
/// expansion of a tree of stances with the primitive catalogue U, ChooseParent and ReWire, and
/// RetrieveBestPlan (Eq. 8). Problem, planner and termination are split as in OMPL:
///   FootstepPlanner p(params); p.setup(problem); p.solve(timeBudget(5.0)); p.bestPlan();
/// The same seed and iteration budget give the same tree and plan.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/planning/footstep_tree.hpp"
#include "wos/planning/planner_parameters.hpp"
#include "wos/planning/planner_status.hpp"
#include "wos/planning/planning_problem.hpp"
#include "wos/planning/reachable_region.hpp"
#include "wos/planning/termination.hpp"

namespace wos::planning {

/// Counters of one planner run.
struct PlannerStatistics {
  std::uint64_t iterations = 0;    ///< iterations of ExpandTree (A*: expansions)
  std::size_t treeSize = 0;        ///< vertices in T (A*: nodes generated)
  double planningSeconds = 0.0;    ///< wall time of solve() calls [s]
  double precomputeSeconds = 0.0;  ///< wall time of the map precomputation [s]
  std::uint64_t rejectedR1 = 0;    ///< candidates rejected by R1
  /// candidates that failed R1 and were moved onto a level (foothold_adjust; then R2-R3 follow)
  std::uint64_t adjusted = 0;
  std::uint64_t rejectedR2 = 0;     ///< candidates rejected by R2
  std::uint64_t rejectedSwing = 0;  ///< candidates rejected by R3 (swing trajectory)
  std::uint64_t rejectedBody = 0;   ///< candidates rejected by R3 (body volume B)
  std::uint64_t added = 0;          ///< vertices added
  std::uint64_t betterParents = 0;  ///< ChooseParent picked a vertex other than v^near
  std::uint64_t rewires = 0;        ///< ReWire reconnections
  std::uint64_t removed = 0;        ///< vertices removed by ReWire (infeasible children's subtrees)
  std::size_t goalVertices = 0;     ///< |V_goal|
  double bestCost = 0.0;            ///< c(v*) (inf without a plan)
  TreeMemory memory;                ///< memory of T
};

/// The interface shared by the RRT* planner and the weighted A* baseline.
class PlannerBase {
 public:
  virtual ~PlannerBase() = default;
  /// Takes the problem; precomputes the map data unless `checker` (for the same map and
  /// parameters) is given. Returns InvalidStart / InvalidGoal, or ExactSolution (the start
  /// stance is in G) or Ready.
  virtual PlannerStatus setup(const PlanningProblem& problem,
                              std::shared_ptr<const FeasibilityChecker> checker = nullptr) = 0;
  /// Plans until `ptc` says stop (or, for A*, the search ends).
  virtual PlannerStatus solve(const PlannerTerminationCondition& ptc) = 0;
  /// The best plan found so far (RetrieveBestPlan), if any.
  virtual std::optional<FootstepPlan> bestPlan() const = 0;
  /// Counters.
  virtual PlannerStatistics statistics() const = 0;
  /// "rrt" or "astar".
  virtual std::string name() const = 0;
  /// The message of the last status, for humans.
  const std::string& message() const { return message_; }

 protected:
  /// The preamble shared by every setup(): not ready, stores the problem, takes `checker` or
  /// builds one for the problem with `params` (R3 treating unknown cells as `unknown`), resets the
  /// statistics.
  void beginSetup(const PlanningProblem& problem, std::shared_ptr<const FeasibilityChecker> checker,
                  const PlannerParameters& params, UnknownCells unknown = UnknownCells::Blocking,
                  double supportTolerance = 0.0);
  /// Checks the start stance (R1 of both feet, alternation) and the goal; sets message_.
  PlannerStatus checkProblem(const PlanningProblem& problem, const FeasibilityChecker& checker);
  std::string message_;                                ///< explanation of the last status
  PlanningProblem problem_;                            ///< the problem of the last setup()
  std::shared_ptr<const FeasibilityChecker> checker_;  ///< the checks on problem_.map
  PlannerStatistics stats_;                            ///< counters since the last setup()
  bool ready_ = false;                                 ///< setup() succeeded
};

/// What UpdateTree (Procedure 6) did.
struct TreeUpdate {
  std::size_t visited = 0;  ///< vertices re-checked on the new map
  std::size_t removed = 0;  ///< vertices removed (violating ones with their subtrees)
  /// The vertices re-checked and kept: they satisfy R1-R3 on the new map.
  std::vector<VertexId> checked;
};

/// Algorithm 1: the RRT*-like footstep planner.
class FootstepPlanner : public PlannerBase {
 public:
  /// Called after every iteration (tests validate the tree there).
  using IterationCallback = std::function<void(const FootstepPlanner&)>;

  /// A planner with the given parameters (validated) and RNG seed.
  explicit FootstepPlanner(PlannerParameters params = {}, std::uint64_t seed = 1);

  PlannerStatus setup(const PlanningProblem& problem,
                      std::shared_ptr<const FeasibilityChecker> checker = nullptr) override;
  /// ExpandTree (Procedure 1) until `ptc`; may be called again to continue (anytime).
  PlannerStatus solve(const PlannerTerminationCondition& ptc) override;
  /// The same, with the progress' elapsed time counted from `since` instead of from now (the
  /// on-line planner expands for Delta T^j - Delta T_e, Sec. 4.3).
  PlannerStatus solve(const PlannerTerminationCondition& ptc,
                      std::chrono::steady_clock::time_point since);

  /// Switches to the on-line rules of Sec. 4.3 (before setup/adopt): candidate heights by
  /// DetermineFootstepHeight (n-bar, z-bar), vertices of unspecified height allowed (never
  /// parents, never in V_goal), and checkers built by setup() ignore unknown cells in R3.
  /// nullopt: the off-line rules.
  void setSensedHeightRule(std::optional<SensedHeightRule> rule) { sensed_ = rule; }
  /// The on-line rules in use, if any.
  const std::optional<SensedHeightRule>& sensedHeightRule() const { return sensed_; }
  /// Takes an existing tree (InitializeTree of Sec. 4.3) instead of rooting a new one at
  /// problem.start: `tree`'s root must be problem.start; `checker` is for problem.map. V_goal is
  /// rebuilt from the tree; the start stance is not re-checked (the caller did).
  void adopt(const PlanningProblem& problem, FootstepTree tree,
             std::shared_ptr<const FeasibilityChecker> checker);
  /// UpdateTree (Procedure 6) from every child of the root on the current map: each vertex gets
  /// its swing foot relocated (implicit), its height by DetermineFootstepHeight (on-line rule) or
  /// R1, and is re-checked for R1-R3 with its incoming swing trajectory regenerated (UpdateEdge);
  /// violating vertices are removed with their subtrees; recursion stops below depth
  /// `maxDepth` (kappa-bar: deeper vertices are kept, only their edge costs are refreshed).
  /// Costs are re-propagated. A vertex whose height becomes unspecified loses its children.
  TreeUpdate updateTree(int maxDepth);
  /// V_fron (Sec. 4.3): the vertices having at least one child of unspecified height.
  std::vector<VertexId> frontierVertices() const;
  std::optional<FootstepPlan> bestPlan() const override;
  PlannerStatistics statistics() const override;
  std::string name() const override { return "rrt"; }

  /// One iteration of Procedure 1: samplePoint, selectVertex, generateCandidate, chooseParent,
  /// AddVertex, reWire.
  /// Returns the new vertex or kNoVertex if the expansion attempt was aborted.
  VertexId iterate();
  /// v* of Eq. (8): the vertex of V_goal with minimum cost; kNoVertex if V_goal is empty.
  VertexId bestGoalVertex() const;
  /// The plan along the branch from the root to v (S_f and S_phi).
  FootstepPlan planTo(VertexId v) const;
  /// The tree T.
  const FootstepTree& tree() const { return tree_; }
  /// The feasibility checks in use.
  const FeasibilityChecker& checker() const { return *checker_; }
  /// The parameters in use.
  const PlannerParameters& parameters() const { return params_; }
  /// The foot-centre cells reachable from the start (off-line setup(); invalid on-line or after
  /// adopt()).
  const ReachableRegion& reachableRegion() const { return region_; }
  /// Re-seeds the random number generator.
  void setSeed(std::uint64_t seed) { rng_.seed(seed); }
  /// Installs a callback run after every iteration.
  void setIterationCallback(IterationCallback cb) { callback_ = std::move(cb); }
  /// Checks the tree's invariants (FootstepTree::validate) and that every stored edge cost
  /// equals l(parent, v); with `deep`, also that every edge's apex equals what Procedure 2 gives
  /// now and every stance passes R2 and B. "" if sound.
  std::string validate(bool deep = false) const;

 private:
  Vec2 samplePoint();
  double uniform01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  /// R1 of a landing at (x, y, theta) of `f`: writes its z (off-line: the patch height; on-line:
  /// DetermineFootstepHeight with the conjecture z of `swing`, the stance's f_swg) and whether it
  /// is known; false if R1 fails.
  bool landingHeight(Footstep& f, const Footstep& swing, bool& known) const;
  /// R2 and R3 of a child of `parent` landing at `to` (the step from parent's f_swg while its
  /// support stands): the apex, or nullopt.
  std::optional<double> stepApex(VertexId parent, const Footstep& to) const;
  /// Selecting a vertex for expansion (Sec. 3.2.3): v^near, nearest to p_rand under mu (Eq. 5).
  VertexId selectVertex(const Vec2& pRand) const;
  /// Generating a candidate vertex (Sec. 3.2.3): a primitive of U applied to v^near's support
  /// that passes R1, R2 and R3 (its swing trajectory by Procedure 2, the body volume B); writes
  /// it to `cand` (with `known` false for an on-line footstep of unspecified height) and returns
  /// its swing apex from v^near, or nullopt if no primitive tried passed.
  std::optional<double> generateCandidate(VertexId near, const Vec2& pRand, Footstep& cand,
                                          bool& known);
  /// ChooseParent's v^min with the edge to `cand`.
  struct ParentChoice {
    VertexId vertex;  ///< v^min
    double edgeCost;  ///< l(v^min, cand)
    double apex;      ///< the swing apex of the step from v^min [m]
  };
  /// ChooseParent (Procedure 3): among v^near and its neighbours N (left in neighbours_ for
  /// reWire), the parent giving cand the least cost whose step to cand passes R2 and R3.
  ParentChoice chooseParent(VertexId near, const Footstep& cand, double apexNear);
  /// ReWire (Procedure 4): every neighbour of v^new that gets cheaper through it (and whose step
  /// from it passes R2 and R3) is reparented under it.
  void reWire(VertexId vNew, const Footstep& cand);
  /// ReWire of one neighbour v whose cost test passed: R2, R3 from swgNew (v^new's swing foot)
  /// to v's support while cand (v^new's support) stands, then reparent v under vNew and
  /// regenerate its children's steps; false if v keeps its parent.
  bool rewireNeighbour(VertexId v, VertexId vNew, const Footstep& cand, const Footstep& swgNew);
  void collectGoalVertices();  // rebuilds V_goal from the whole tree (adopt, updateTree)

  PlannerParameters params_;
  std::mt19937_64 rng_;
  std::optional<SensedHeightRule> sensed_;
  FootstepTree tree_;
  ReachableRegion region_;                 // off-line: where a foot can be (setup())
  std::vector<std::int32_t> sampleCells_;  // sample_reachable: the region's cells to sample in
  bool goalUnreachable_ = false;           // no reachable cell overlaps G: solve() stops at once
  mutable std::vector<VertexId> goalVertices_;  // V_goal (may hold dead ids until pruned)
  mutable VertexId bestCache_ = kNoVertex;
  mutable bool bestDirty_ = true;
  IterationCallback callback_;
  // Scratch.
  std::vector<VertexId> neighbours_;
  std::vector<VertexId> rewireCandidates_;  // neighbours passing ReWire's cost test, by id
  struct Candidate {
    double cost, edge;
    VertexId v;
  };
  std::vector<Candidate> candidates_;
  std::vector<std::size_t> order_;  // primitives in the order they are tried
  std::vector<double> scores_;      // mu of each primitive's stance to p_rand
  std::vector<double> childApex_;   // rewire_keeps_subtrees: the children's regenerated apexes
};

}  // namespace wos::planning
