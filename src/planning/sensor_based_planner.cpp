#include "wos/planning/sensor_based_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "wos/core/angles.hpp"
#include "wos/core/error.hpp"

namespace wos::planning {
namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SensorBasedFootstepPlanner::SensorBasedFootstepPlanner(PlannerParameters params,
                                                       SensorPlannerSettings settings,
                                                       std::uint64_t seed)
    : params_(std::move(params)), settings_(settings), planner_(params_, seed) {
  if (!(settings_.knownFraction >= 0 && settings_.knownFraction < 1))
    throw InputError("sensor planner", "known_fraction", "n-bar must lie in [0, 1)",
                     std::to_string(settings_.knownFraction));
  if (!(settings_.heightTolerance >= 0))
    throw InputError("sensor planner", "height_tolerance", "z-bar must be >= 0",
                     std::to_string(settings_.heightTolerance));
  if (settings_.maxUpdateDepth < 1)
    throw InputError("sensor planner", "max_update_depth", "kappa-bar must be >= 1",
                     std::to_string(settings_.maxUpdateDepth));
  if (!(settings_.kGammaStance >= 0))
    throw InputError("sensor planner", "k_gamma_stance", "must be >= 0",
                     std::to_string(settings_.kGammaStance));
  // The repair searches (2 reach / cell + 1)^2 shifts: bounded, and NaN refused.
  if (!(settings_.landingRepairReach >= 0 &&
        settings_.landingRepairReach <= kMaxLandingRepairReach))
    throw InputError("sensor planner", "landing_repair_reach", "must lie in [0, 0.5] m",
                     std::to_string(settings_.landingRepairReach));
  if (!(settings_.landingRepairMargin >= 0 && settings_.landingRepairMargin <= 0.1))
    throw InputError("sensor planner", "landing_repair_margin", "must lie in [0, 0.1] m",
                     std::to_string(settings_.landingRepairMargin));
  if (!(settings_.standingSoleFraction > 0 && settings_.standingSoleFraction <= 1))
    throw InputError("sensor planner", "standing_sole_fraction", "must lie in (0, 1]",
                     std::to_string(settings_.standingSoleFraction));
  planner_.setSensedHeightRule(
      SensedHeightRule{settings_.knownFraction, settings_.heightTolerance});
}

double SensorBasedFootstepPlanner::zeta(const Stance& a, const Stance& b) const {
  const auto gamma = [&](const Footstep& f, const Footstep& g) {  // Eq. (4)
    return (f.position - g.position).norm() +
           settings_.kGammaStance * std::abs(angleDiff(f.theta, g.theta));
  };
  return gamma(a.swing, b.swing) + gamma(a.support, b.support);  // Eq. (23)
}

double SensorBasedFootstepPlanner::costToGo(const Footstep& support) const {
  // At least d / L steps remain (L: the longest primitive, the most a support foot advances per
  // step), each costing at least stepCostLowerBound_ (Sec. 4.5).
  const double d = std::max(0.0, (support.xy() - goal_.center).norm() - goal_.radius);
  return d / params_.catalogue.longestPrimitive() * stepCostLowerBound_;
}

namespace {

// checkStart's R1 on the cells `c` under a foot at height z: the robot stands there, so the
// known fraction is not asked, only that no hole lies under the sole and every known cell is
// within z-bar of the foot's height.
bool standsOn(const FootprintSurvey& c, double z, double zBar) {
  return c.holes == 0 && (c.known == 0 || (c.maxZ - z <= zBar && z - c.minZ <= zBar));
}
// ... of one footstep at (xy, its yaw) and height z, under its whole (enlarged) sole.
bool standsOn(const FeasibilityChecker& checker, const Vec2& xy, double yaw, double z,
              double zBar) {
  return standsOn(checker.surveyFootprint(xy, yaw), z, zBar);
}

// The start check's rule for the foot the robot stands on and lifts next: standsOn under the
// middle of its sole (`fraction` of the checker's sole's length and width, enlarged or not,
// about its centre).
bool standsOnMiddle(const FeasibilityChecker& checker, const Footstep& f, double fraction,
                    double zBar) {
  if (fraction >= 1.0) return standsOn(checker, f.xy(), f.theta, f.position.z(), zBar);
  const FootGeometry& sole = checker.foot();
  const double margin = checker.parameters().footprintMargin;
  const FootGeometry middle{fraction * (sole.length + 2 * margin),
                            fraction * (sole.width + 2 * margin)};
  return standsOn(checker.surveyRect(footprintOf(f.xy(), f.theta, middle)), f.position.z(), zBar);
}

}  // namespace

std::string SensorBasedFootstepPlanner::checkStart(const Stance& s,
                                                   const FeasibilityChecker& checker) const {
  if (s.swing.foot == s.support.foot) return "the stance has the same foot twice";
  const double zBar = settings_.heightTolerance;
  if (!standsOnMiddle(checker, s.swing, settings_.standingSoleFraction, zBar))
    return "the swing foot (the one stood on) violates R1 on the map under the middle of its "
           "sole (hole or known cell farther than z-bar from its z)";
  if (!standsOn(checker, s.support.xy(), s.support.theta, s.support.position.z(), zBar))
    return "the support foot violates R1 on the map (hole or known cell farther than z-bar from "
           "its z)";
  return {};
}

std::optional<Vec2> SensorBasedFootstepPlanner::repairLanding(
    const Stance& s, const FeasibilityChecker& checker) const {
  const double zBar = settings_.heightTolerance;
  if (s.swing.foot == s.support.foot || settings_.landingRepairReach <= 0.0 ||
      !standsOnMiddle(checker, s.swing, settings_.standingSoleFraction, zBar))
    return std::nullopt;
  const double res = checker.map().resolution();
  const int n = static_cast<int>(std::floor(settings_.landingRepairReach / res + 1e-9));
  std::vector<Vec2> shifts;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Vec2 d(i * res, j * res);
      if (d.norm() <= settings_.landingRepairReach + 1e-9) shifts.push_back(d);
    }
  std::stable_sort(shifts.begin(), shifts.end(),
                   [](const Vec2& a, const Vec2& b) { return a.squaredNorm() < b.squaredNorm(); });
  const Footstep& f = s.support;
  const double m = settings_.landingRepairMargin;
  for (const Vec2& d : shifts) {
    Footstep moved = f;
    moved.position.head<2>() += d;
    bool holds = checker.kinematicallyAdmissible(moved, s.swing);  // R2 from the support foot
    for (const Vec2& e : {Vec2(0, 0), Vec2(m, 0), Vec2(-m, 0), Vec2(0, m), Vec2(0, -m)}) {
      if (!holds) break;
      holds = standsOn(checker, moved.xy() + e, f.theta, f.position.z(), zBar);
    }
    if (holds) return d;
  }
  return std::nullopt;
}

PlannerStatus SensorBasedFootstepPlanner::replan(const Stance& next, const GoalRegion& goal,
                                                 std::shared_ptr<const ElevationMap> map,
                                                 const FootGeometry& foot,
                                                 const PlannerTerminationCondition& ptc,
                                                 std::optional<Bounds> sampling) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!map) throw InputError("sensor planner", "map", "no elevation map given");
  if (!(goal.radius > 0))
    throw InputError("sensor planner", "goal.radius", "must be positive",
                     std::to_string(goal.radius));
  ++invocations_;
  stats_ = {};
  stats_.invocation = invocations_;
  plan_.reset();
  goal_ = goal;
  // The cheapest possible step: l_1 always, l_2 >= 0, and l_3 >= 1 / sigma with sigma at most the
  // distance to the map border (the outside counts as differing), on this map or any later one.
  const Bounds mb = map->bounds();
  const double sigmaBound =
      0.5 * std::min(mb.max.x() - mb.min.x(), mb.max.y() - mb.min.y()) + map->resolution();
  stepCostLowerBound_ = params_.weights.steps +
                        params_.weights.clearance / std::max(sigmaBound, params_.minClearance) +
                        params_.weights.margin / std::max(params_.maxMargin, params_.minMargin);

  auto checker = std::make_shared<FeasibilityChecker>(map, params_, foot, UnknownCells::Ignored,
                                                      settings_.heightTolerance);
  stats_.precomputeSeconds = checker->precomputeSeconds();
  landingRepair_.reset();
  if (std::string why = checkStart(next, *checker); !why.empty()) {
    landingRepair_ = repairLanding(next, *checker);
    stats_.invalidStart = std::move(why);
    stats_.invalidStart += landingRepair_ ? "; a landing repair moves the support foot"
                                          : "; no landing repair within reach";
    stats_.outcome = PlannerStatus::InvalidStart;
    stats_.planningSeconds = seconds(t0);
    return stats_.outcome;  // T^j and its v* are kept for the next invocation
  }
  PlanningProblem problem;
  problem.map = map;
  problem.start = next;
  problem.goal = goal;
  problem.foot = foot;
  problem.samplingBounds = sampling;

  // InitializeTree (Procedure 5).
  std::vector<VertexId> previousBranch;  // the previous v*'s branch below v^root, in new ids
  const FootstepTree& old = planner_.tree();
  VertexId vRoot = kNoVertex;
  if (hasTree_) {
    // NearestVertex under zeta (Eq. 23), among vertices of known height whose support foot is
    // next's (their subtrees keep the alternation). Ties go to the previous v*'s branch: the tree
    // may hold the same stance twice (the same primitive drawn twice from one vertex), and the
    // robot is following that branch.
    double best = std::numeric_limits<double>::infinity();
    const auto consider = [&](VertexId v) {
      const Vertex& x = old.vertex(v);
      if (!x.alive || !x.heightKnown || x.support.foot != next.support.foot) return;
      const double z = zeta(old.stance(v), next);
      if (z < best) best = z, vRoot = v;
    };
    if (best_ != kNoVertex && static_cast<std::size_t>(best_) < old.idCount() &&
        old.vertex(best_).alive) {
      std::vector<VertexId> branch;
      for (VertexId u = best_; u != kNoVertex; u = old.vertex(u).parent) branch.push_back(u);
      for (auto it = branch.rbegin(); it != branch.rend(); ++it) consider(*it);
    }
    for (std::size_t i = 0; i < old.idCount(); ++i) consider(static_cast<VertexId>(i));
  }
  if (vRoot == kNoVertex) {
    FootstepTree fresh(params_.rrt.kMu, params_.rrt.kGamma);
    fresh.reset(next);
    planner_.adopt(problem, std::move(fresh), checker);
  } else {
    std::vector<VertexId> oldToNew;
    FootstepTree t = old.extractSubtree(vRoot, &oldToNew);
    if (best_ != kNoVertex && static_cast<std::size_t>(best_) < old.idCount() &&
        old.vertex(best_).alive && old.isAncestorOrSelf(vRoot, best_)) {
      for (VertexId u = best_; u != vRoot; u = old.vertex(u).parent)
        previousBranch.push_back(oldToNew[static_cast<std::size_t>(u)]);
      std::reverse(previousBranch.begin(), previousBranch.end());
    }
    t.relocateRoot(next);  // UpdateVertex(T^{j+1}, v^root, (f_swg^{j+1}, f_sup^{j+1}))
    planner_.adopt(problem, std::move(t), checker);
  }
  hasTree_ = true;
  stats_.reusedVertices = planner_.tree().size();

  // UpdateTree (Procedure 6) from every child of the root.
  const auto tUpdate = std::chrono::steady_clock::now();
  const TreeUpdate up = planner_.updateTree(settings_.maxUpdateDepth);
  stats_.updateSeconds = seconds(tUpdate);
  stats_.removedVertices = up.removed;
  const FootstepTree& tree = planner_.tree();
  firstNewId_ = tree.idCount();
  checked_.assign(firstNewId_, 0);
  for (VertexId v : up.checked) checked_[static_cast<std::size_t>(v)] = 1;
  stats_.initializeSeconds = seconds(t0);

  // ExpandTree for Delta T^j - Delta T_e.
  planner_.solve(ptc, t0);
  stats_.iterations = planner_.statistics().iterations;

  // RetrieveBestPlan.
  best_ = planner_.bestGoalVertex();
  const std::vector<VertexId> frontier = planner_.frontierVertices();
  stats_.frontierVertices = frontier.size();
  if (best_ != kNoVertex) {  // Eq. (8)
    stats_.outcome = PlannerStatus::ExactSolution;
    stats_.bestCost = tree.vertex(best_).cost;
  } else if (!frontier.empty()) {  // Eq. (24); ties: the vertex nearer to G
    // The root takes part only if it is the only frontier vertex: with an admissible g, c + g
    // never decreases along a branch, so the root (c = 0) would beat every other frontier vertex
    // and the plan would have no step, while its unknown neighbours lie where the camera cannot
    // see from here (Sec. 4.5 expects the plan to lead towards the frontier).
    const bool rootOnly = frontier.size() == 1 && frontier.front() == tree.root();
    double bestF = std::numeric_limits<double>::infinity(), bestD = bestF;
    for (VertexId v : frontier) {
      if (v == tree.root() && !rootOnly) continue;
      const Footstep& f = tree.vertex(v).support;
      const double c = tree.vertex(v).cost + costToGo(f);
      const double d = (f.xy() - goal.center).norm();
      if (c < bestF || (c == bestF && d < bestD)) bestF = c, bestD = d, best_ = v;
    }
    stats_.outcome = PlannerStatus::Frontier;
    stats_.bestCost = bestF;
  } else {
    // Fig. 17: the deepest vertex of the previous v*'s branch that survived (it is on the same
    // branch unless ReWire found it a cheaper parent, which is as valid) and has a child in
    // T^{j+1}, so that the robot never stops in a stance from which no step is feasible (the
    // deepest survivor lies next to what invalidated the rest, and can be such a trap).
    for (auto it = previousBranch.rbegin(); it != previousBranch.rend(); ++it)
      if (tree.vertex(*it).alive && tree.vertex(*it).heightKnown &&
          tree.vertex(*it).firstChild != kNoVertex) {
        best_ = *it;
        break;
      }
    if (best_ != kNoVertex) {
      stats_.outcome = PlannerStatus::KeptValidPart;
      stats_.bestCost = tree.vertex(best_).cost;
    } else {
      stats_.outcome = PlannerStatus::NoPlan;
      stats_.bestCost = std::numeric_limits<double>::infinity();
    }
  }
  if (best_ != kNoVertex) {
    plan_ = planner_.planTo(best_);
    stats_.planSteps = plan_->steps.size();
  }
  const PlannerStatistics ps = planner_.statistics();  // reset by adopt(): this invocation's
  stats_.goalVertices = ps.goalVertices;
  stats_.rejectedR1 = ps.rejectedR1;
  stats_.rejectedR2 = ps.rejectedR2;
  stats_.rejectedSwing = ps.rejectedSwing;
  stats_.rejectedBody = ps.rejectedBody;
  stats_.added = ps.added;
  stats_.adjusted = ps.adjusted;
  stats_.treeSize = tree.size();
  stats_.planningSeconds = seconds(t0);
  return stats_.outcome;
}

PlannerTerminationCondition SensorBasedFootstepPlanner::subgoalFound() const {
  return PlannerTerminationCondition([this](const PlannerProgress& p) {
    return planner_.tree().unknownHeightCount() > 0 ||
           p.bestCost() < std::numeric_limits<double>::infinity();
  });
}

const std::optional<FootstepPlan>& SensorBasedFootstepPlanner::plan() const {
  return plan_;
}
const ReplanStatistics& SensorBasedFootstepPlanner::statistics() const {
  return stats_;
}
const FootstepTree& SensorBasedFootstepPlanner::tree() const {
  return planner_.tree();
}
const PlannerParameters& SensorBasedFootstepPlanner::parameters() const {
  return params_;
}

std::string SensorBasedFootstepPlanner::validate() const {
  if (!hasTree_) return {};
  if (std::string e = planner_.validate(false); !e.empty()) return e;
  const FootstepTree& t = planner_.tree();
  const FeasibilityChecker& ck = planner_.checker();
  const SensedHeightRule rule{settings_.knownFraction, settings_.heightTolerance};
  for (std::size_t i = 1; i < t.idCount(); ++i) {
    const auto v = static_cast<VertexId>(i);
    const Vertex& x = t.vertex(v);
    if (!x.alive) continue;
    const std::string at = "vertex " + std::to_string(i) + ": ";
    if (!t.vertex(x.parent).heightKnown) return at + "its parent has an unspecified height";
    // Vertices deeper than kappa-bar that no invocation re-checked keep the older map's checks.
    if (i < firstNewId_ && !checked_[i]) continue;
    const Footstep& sup = t.vertex(x.parent).support;
    const SensedHeight h = ck.sensedHeight(x.support.xy(), x.support.theta, sup.position.z(), rule);
    if (!h.feasible) return at + "violates R1 on the last map";
    if (h.known != x.heightKnown || std::abs(h.z - x.support.position.z()) > 1e-9)
      return at + "height differs from DetermineFootstepHeight on the last map";
    if (!ck.kinematicallyAdmissible(x.support, sup)) return at + "violates R2";
    const auto apex = ck.swingApex(t.swingOf(x.parent), x.support);
    if (!apex || *apex != x.apexHeight) return at + "swing trajectory violates R3 or is stale";
    if (!ck.bodyCollisionFree(sup, x.support)) return at + "body volume B violates R3";
  }
  if (best_ != kNoVertex && (!t.vertex(best_).alive || !t.vertex(best_).heightKnown))
    return "v* is not a vertex of known height";
  return {};
}

}  // namespace wos::planning
