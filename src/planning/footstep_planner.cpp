#include "wos/planning/footstep_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"

namespace wos::planning {

std::string toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::ExactSolution:
      return "exact_solution";
    case PlannerStatus::Timeout:
      return "timeout";
    case PlannerStatus::Exhausted:
      return "exhausted";
    case PlannerStatus::MemoryLimit:
      return "memory_limit";
    case PlannerStatus::InvalidStart:
      return "invalid_start";
    case PlannerStatus::InvalidGoal:
      return "invalid_goal";
    case PlannerStatus::NotSetUp:
      return "not_set_up";
  }
  return "unknown";
}

PlanningProblem PlanningProblem::fromScenario(const Scenario& s) {
  PlanningProblem p;
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  p.start = initialStance(s, *map);
  p.map = std::move(map);
  p.goal = s.goal;
  p.foot = s.foot;
  return p;
}

PlannerStatus PlannerBase::checkProblem(const PlanningProblem& problem,
                                        const FeasibilityChecker& checker) {
  const Stance& s = problem.start;
  if (s.swing.foot == s.support.foot) {
    message_ = "the initial stance has the same foot twice";
    return PlannerStatus::InvalidStart;
  }
  for (const Footstep* f : {&s.swing, &s.support}) {
    const auto z = checker.footstepHeight(f->xy(), f->theta);
    if (!z || std::abs(*z - f->position.z()) > checker.parameters().heightTolerance) {
      message_ = std::string("the initial ") + (f == &s.swing ? "swing" : "support") +
                 " foot violates R1 (footprint not on one patch at its height, margin " +
                 std::to_string(checker.parameters().footprintMargin) + " m)";
      return PlannerStatus::InvalidStart;
    }
  }
  if (!(problem.goal.radius > 0) || !problem.map->bounds().contains(problem.goal.center)) {
    message_ = "the goal region lies off the map or has no positive radius";
    return PlannerStatus::InvalidGoal;
  }
  message_.clear();
  return PlannerStatus::Timeout;
}

FootstepPlanner::FootstepPlanner(PlannerParameters params, std::uint64_t seed)
    : params_(std::move(params)), rng_(seed), tree_(params_.kMu, params_.kGamma) {
  params_.validate();
}

PlannerStatus FootstepPlanner::setup(const PlanningProblem& problem,
                                     std::shared_ptr<const FeasibilityChecker> checker) {
  ready_ = false;
  problem_ = problem;
  checker_ = checker ? std::move(checker)
                     : std::make_shared<FeasibilityChecker>(problem.map, params_, problem.foot);
  stats_ = {};
  stats_.precomputeSeconds = checker_->precomputeSeconds();
  goalVertices_.clear();
  bestDirty_ = true;
  const PlannerStatus st = checkProblem(problem, *checker_);
  if (st != PlannerStatus::Timeout) return st;
  tree_ = FootstepTree(params_.kMu, params_.kGamma);
  tree_.reset(problem.start);  // Algorithm 1, lines 1-2
  if (problem.goal.contains(problem.start.support.xy())) goalVertices_.push_back(tree_.root());
  ready_ = true;
  return goalVertices_.empty() ? PlannerStatus::Timeout : PlannerStatus::ExactSolution;
}

Vec2 FootstepPlanner::samplePoint() {
  if (params_.goalBias > 0 && uniform01() < params_.goalBias) {
    const double r = problem_.goal.radius * std::sqrt(uniform01());
    const double a = 2 * kPi * uniform01();
    return problem_.goal.center + r * Vec2(std::cos(a), std::sin(a));
  }
  const Bounds b = problem_.sampling();
  return {b.min.x() + (b.max.x() - b.min.x()) * uniform01(),
          b.min.y() + (b.max.y() - b.min.y()) * uniform01()};
}

VertexId FootstepPlanner::iterate() {
  ++stats_.iterations;
  const FeasibilityChecker& ck = *checker_;
  // Selecting a vertex for expansion (Sec. 3.2.3).
  const Vec2 pRand = samplePoint();
  const VertexId near = tree_.nearest(pRand);
  if (near == kNoVertex) return kNoVertex;
  // Generating a candidate vertex: a primitive of the subset of id(v^near) -- uniformly random
  // (the paper), or with probability primitive_greedy the one whose new stance is closest to
  // p_rand under mu; with primitive_attempts > 1 the next ones in that order (random order
  // without repetition, or increasing mu) until one passes R1-R3.
  const Footstep supNear = tree_.vertex(near).support;
  const Footstep swgNear = tree_.swingOf(near);
  const auto& prims = params_.catalogue.forSupport(supNear.foot);
  const std::size_t attempts =
      std::min(prims.size(), static_cast<std::size_t>(params_.primitiveAttempts));
  const bool greedy = params_.primitiveGreedy > 0 && uniform01() < params_.primitiveGreedy;
  order_.resize(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) order_[i] = i;
  if (greedy) {
    scores_.resize(prims.size());
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const Footstep f = PrimitiveCatalogue::apply(supNear, prims[i]);
      scores_[i] = FootstepTree::muOfStance(supNear, f, pRand, params_.kMu);
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return scores_[a] < scores_[b]; });
  }
  Footstep cand;
  std::optional<double> hNear;
  for (std::size_t j = 0; j < attempts && !hNear; ++j) {
    if (!greedy) {  // partial Fisher-Yates: order_[j] uniform among the untried ones
      const std::size_t left = prims.size() - j;
      const auto k =
          std::min(left - 1, static_cast<std::size_t>(uniform01() * static_cast<double>(left)));
      std::swap(order_[j], order_[j + k]);
    }
    cand = PrimitiveCatalogue::apply(supNear, prims[order_[j]]);
    const auto z = ck.footstepHeight(cand.xy(), cand.theta);  // R1
    if (!z) {
      ++stats_.rejectedR1;
      continue;
    }
    cand.position.z() = *z;
    if (!ck.kinematicallyAdmissible(cand, supNear)) {  // R2 (Eq. 2 is the one U cannot ensure)
      ++stats_.rejectedR2;
      continue;
    }
    const auto h = ck.swingApex(swgNear, cand);  // R3 (i), Procedure 2
    if (!h) {
      ++stats_.rejectedSwing;
      continue;
    }
    if (!ck.bodyCollisionFree(supNear, cand)) {  // R3 (ii)
      ++stats_.rejectedBody;
      continue;
    }
    hNear = h;
  }
  if (!hNear) return kNoVertex;

  // ChooseParent (Procedure 3). The cost test comes first (it is cheap); candidates are tried in
  // order of cost, which yields exactly the procedure's v^min (ties: first in N's order).
  tree_.neighbours(cand, supNear.foot, params_.rNeigh, neighbours_);
  const double lNear = ck.edgeCost(swgNear, cand);
  VertexId vMin = near;
  double lMin = lNear, hMin = *hNear;
  const double cNear = tree_.vertex(near).cost + lNear;
  candidates_.clear();
  for (VertexId v : neighbours_) {
    const Vertex& x = tree_.vertex(v);
    if (v == near || !x.heightKnown) continue;
    const double l = ck.edgeCost(tree_.swingOf(v), cand);
    if (x.cost + l < cNear) candidates_.push_back({x.cost + l, l, v});
  }
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  for (const Candidate& c : candidates_) {
    const Footstep& sup = tree_.vertex(c.v).support;
    if (!ck.kinematicallyAdmissible(cand, sup)) continue;
    const auto h = ck.swingApex(tree_.swingOf(c.v), cand);
    if (!h || !ck.bodyCollisionFree(sup, cand)) continue;
    vMin = c.v;
    lMin = c.edge;
    hMin = *h;
    ++stats_.betterParents;
    break;
  }
  // v^new = (f_sup^min, f_sup^cand): its swing foot is v^min's support by construction.
  const VertexId vNew = tree_.addVertex(vMin, cand, lMin, hMin);
  ++stats_.added;
  if (problem_.goal.contains(cand.xy())) {
    goalVertices_.push_back(vNew);
    bestDirty_ = true;
  }

  // ReWire (Procedure 4).
  const Footstep swgNew = tree_.swingOf(vNew);
  for (VertexId v : neighbours_) {
    const Vertex& x = tree_.vertex(v);
    if (!x.alive || v == tree_.root()) continue;
    const double l = ck.edgeCost(swgNew, x.support);
    if (!(tree_.vertex(vNew).cost + l < x.cost)) continue;
    if (!ck.kinematicallyAdmissible(x.support, cand)) continue;
    const auto h = ck.swingApex(swgNew, x.support);
    if (!h || !ck.bodyCollisionFree(cand, x.support)) continue;
    // Ancestors of v^new cost no more than v^new (Sec. 3.2.3); this guards rounding only.
    if (tree_.isAncestorOrSelf(v, vNew)) continue;
    tree_.reparent(v, vNew, l, *h);  // relocates v's swing foot to f_sup^new
    ++stats_.rewires;
    bestDirty_ = true;
    // The children's steps now start from the relocated swing foot: regenerate them.
    for (VertexId c : tree_.children(v)) {
      const Footstep& sup = tree_.vertex(c).support;
      const auto hc = ck.swingApex(cand, sup);
      if (hc)
        tree_.setEdge(c, ck.edgeCost(cand, sup), *hc);
      else
        stats_.removed += tree_.removeSubtree(c);
    }
    tree_.propagateCosts(v);
  }
  return vNew;
}

PlannerStatus FootstepPlanner::solve(const PlannerTerminationCondition& ptc) {
  if (!ready_) {
    if (message_.empty()) message_ = "solve() before a successful setup()";
    return PlannerStatus::NotSetUp;
  }
  const auto t0 = std::chrono::steady_clock::now();
  PlannerProgress progress;
  progress.bestCostFn = [this]() {
    const VertexId v = bestGoalVertex();
    return v == kNoVertex ? std::numeric_limits<double>::infinity() : tree_.vertex(v).cost;
  };
  const std::uint64_t startIterations = stats_.iterations;
  while (true) {
    progress.iterations = stats_.iterations - startIterations;
    progress.elapsedSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ptc(progress)) break;
    iterate();
    if (callback_) callback_(*this);
  }
  stats_.planningSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (bestGoalVertex() != kNoVertex) {
    message_.clear();
    return PlannerStatus::ExactSolution;
  }
  message_ = "no footstep reached the goal region within the budget (" +
             std::to_string(stats_.iterations) + " iterations, " + std::to_string(tree_.size()) +
             " vertices)";
  return PlannerStatus::Timeout;
}

VertexId FootstepPlanner::bestGoalVertex() const {
  if (!bestDirty_) return bestCache_;
  // Eq. (8); dead vertices are dropped from V_goal lazily.
  auto& goals = goalVertices_;
  std::erase_if(goals, [&](VertexId v) { return !tree_.vertex(v).alive; });
  VertexId best = kNoVertex;
  double c = std::numeric_limits<double>::infinity();
  for (VertexId v : goals)
    if (tree_.vertex(v).cost < c) c = tree_.vertex(v).cost, best = v;
  bestCache_ = best;
  bestDirty_ = false;
  return best;
}

FootstepPlan FootstepPlanner::planTo(VertexId v) const {
  std::vector<VertexId> branch;
  for (VertexId u = v; u != kNoVertex; u = tree_.vertex(u).parent) branch.push_back(u);
  std::reverse(branch.begin(), branch.end());
  FootstepPlan plan;
  plan.footsteps.push_back(tree_.swingOf(tree_.root()));  // f^1
  for (VertexId u : branch) plan.footsteps.push_back(tree_.vertex(u).support);
  for (std::size_t i = 1; i < branch.size(); ++i) {
    const VertexId u = branch[i];
    // Step phi^(i): the parent's swing foot goes to u's support foot.
    plan.steps.push_back(checker_->trajectory(tree_.swingOf(branch[i - 1]), tree_.vertex(u).support,
                                              tree_.vertex(u).apexHeight));
  }
  return plan;
}

std::optional<FootstepPlan> FootstepPlanner::bestPlan() const {
  if (!ready_) return std::nullopt;
  const VertexId v = bestGoalVertex();
  if (v == kNoVertex) return std::nullopt;
  return planTo(v);
}

PlannerStatistics FootstepPlanner::statistics() const {
  PlannerStatistics s = stats_;
  s.treeSize = tree_.size();
  if (ready_) {
    const VertexId v = bestGoalVertex();
    s.goalVertices = goalVertices_.size();
    s.bestCost = v == kNoVertex ? std::numeric_limits<double>::infinity() : tree_.vertex(v).cost;
    s.memory = tree_.memory();
  }
  return s;
}

std::string FootstepPlanner::validate(bool deep) const {
  if (!ready_) return {};
  std::string e = tree_.validate(1e-9);
  if (!e.empty()) return e;
  const FeasibilityChecker& ck = *checker_;
  for (std::size_t i = 1; i < tree_.idCount(); ++i) {
    const auto v = static_cast<VertexId>(i);
    const Vertex& x = tree_.vertex(v);
    if (!x.alive) continue;
    const Footstep& from = tree_.swingOf(x.parent);
    const double l = ck.edgeCost(from, x.support);
    if (std::abs(l - x.edgeCost) > 1e-12)
      return "vertex " + std::to_string(i) + ": stored edge cost differs from l(parent, v)";
    if (!deep) continue;
    const auto h = ck.swingApex(from, x.support);
    if (!h || *h != x.apexHeight)
      return "vertex " + std::to_string(i) + ": edge apex is stale (Procedure 2 gives another h)";
    if (!ck.kinematicallyAdmissible(x.support, tree_.vertex(x.parent).support) ||
        !ck.bodyCollisionFree(tree_.vertex(x.parent).support, x.support))
      return "vertex " + std::to_string(i) + ": stance violates R2 or B";
  }
  return {};
}

}  // namespace wos::planning
