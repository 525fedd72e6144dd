#include "wos/planning/astar_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"

namespace wos::planning {
namespace {

// Heap order: smallest f first; ties broken by smallest h, then first pushed.
bool worse(const auto& a, const auto& b) {
  if (a.f != b.f) return a.f > b.f;
  if (a.h != b.h) return a.h > b.h;
  return a.order > b.order;
}

}  // namespace

std::size_t AStarFootstepPlanner::KeyHash::operator()(const Key& k) const {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (std::int32_t q : k.q) {
    h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(q)) + 0x9E3779B97F4A7C15ull +
         (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
  }
  return static_cast<std::size_t>(h ^ (h >> 31));
}

AStarFootstepPlanner::AStarFootstepPlanner(PlannerParameters params) : params_(std::move(params)) {
  params_.validate();
}

AStarFootstepPlanner::Key AStarFootstepPlanner::keyOf(const Footstep& swing,
                                                      const Footstep& support) const {
  // A bin of 0: exact states, coordinates rounded to the nearest 1e-6 (two sums of the same
  // primitives in another order differ by ~1e-16, so they round alike unless they straddle a
  // half-quantum, which only costs a duplicate node).
  constexpr double kExact = 1e-6;
  const double pb = params_.astar.positionBin, yb = params_.astar.yawBin;
  const auto qp = [&](double v) {
    return static_cast<std::int32_t>(pb > 0 ? std::floor(v / pb) : std::round(v / kExact));
  };
  const auto qa = [&](double a) {
    const double t = wrapAngle(a) + kPi;
    return static_cast<std::int32_t>(yb > 0 ? std::floor(t / yb) : std::round(t / kExact));
  };
  return {{qp(swing.position.x()), qp(swing.position.y()), qa(swing.theta),
           qp(support.position.x()), qp(support.position.y()), qa(support.theta)}};
}

double AStarFootstepPlanner::heuristic(const Footstep& swing, const Footstep& support,
                                       bool swingByStep) const {
  if (bound_.valid()) return bound_.steps(swing, support, swingByStep) * stepCostLowerBound_;
  const double d =
      std::max(0.0, (support.xy() - problem_.goal.center).norm() - problem_.goal.radius);
  return d / params_.catalogue.longestPrimitive() * stepCostLowerBound_;
}

double AStarFootstepPlanner::costLowerBound() const {
  if (goal_ >= 0 && params_.astar.weight == 1 && exactStates())
    return nodes_[static_cast<std::size_t>(goal_)].g;
  if (!exactStates() || params_.astar.weight != 1) return rootBound_;
  if (exhausted_) return std::numeric_limits<double>::infinity();
  // Some stance of an optimal plan is on the open list with its optimal g (the states are exact,
  // h is admissible, and a stance whose g improves is expanded again): its f <= the optimum. The
  // heap's top is at most every entry's f, stale ones included.
  return open_.empty() ? rootBound_ : std::max(rootBound_, open_.front().f);
}

double AStarFootstepPlanner::kinematicLowerBound() const {
  if (!ready_) return 0.0;
  const ReachableRegion region(*checker_, problem_.start);
  const StepLowerBound b(*checker_, region, problem_.goal,
                         StepReach::ofKinematics(params_.kinematics));
  return b.steps(problem_.start.swing, problem_.start.support, false) * stepCostLowerBound_;
}

void AStarFootstepPlanner::push(std::int32_t n) {
  Node& x = nodes_[static_cast<std::size_t>(n)];
  const double h = heuristic(swingOf(n), x.support, x.parent >= 0);
  if (!std::isfinite(h)) {  // no plan from this stance: it is never expanded
    x.closed = x.dead = true;
    ++deadEnds_;
    return;
  }
  open_.push_back({x.g + params_.astar.weight * h, h, pushes_++, n});
  std::push_heap(open_.begin(), open_.end(),
                 [](const auto& a, const auto& b) { return worse(a, b); });
}

PlannerStatus AStarFootstepPlanner::setup(const PlanningProblem& problem,
                                          std::shared_ptr<const FeasibilityChecker> checker) {
  beginSetup(problem, std::move(checker), params_);  // problem_: the start heights filled in
  nodes_.clear();
  index_.clear();
  open_.clear();
  goal_ = -1;
  bound_ = StepLowerBound();
  rootBound_ = 0.0;
  deadEnds_ = 0;
  exhausted_ = false;
  const PlannerStatus st = checkProblem(problem_, *checker_);
  if (st != PlannerStatus::Ready) return st;
  // The cheapest possible step: l_1 always, l_3 at least 1 / (largest clearance) (Eq. 7).
  double maxClearance = params_.minClearance;
  const ElevationMap& m = *problem_.map;
  for (int iy = 0; iy < m.cellsY(); ++iy)
    for (int ix = 0; ix < m.cellsX(); ++ix)
      maxClearance = std::max(maxClearance, checker_->clearance(m.center({ix, iy})));
  stepCostLowerBound_ = params_.weights.steps + params_.weights.clearance / maxClearance +
                        params_.weights.margin / std::max(params_.maxMargin, params_.minMargin);
  if (params_.astar.heuristic == 1) {
    const ReachableRegion region(*checker_, problem_.start);
    bound_ =
        StepLowerBound(*checker_, region, problem_.goal, StepReach::ofCatalogue(params_.catalogue));
    stats_.precomputeSeconds += region.seconds() + bound_.seconds();
  }
  rootSwing_ = problem_.start.swing;
  rootBound_ = heuristic(problem_.start.swing, problem_.start.support, false);
  nodes_.push_back({problem_.start.support, 0.0, 0.0f, -1, false, false});
  index_.emplace(keyOf(problem_.start.swing, problem_.start.support), 0);
  push(0);
  ready_ = true;
  return PlannerStatus::Ready;
}

PlannerStatus AStarFootstepPlanner::solve(const PlannerTerminationCondition& ptc) {
  if (!ready_) return PlannerStatus::NotSetUp;
  const auto t0 = std::chrono::steady_clock::now();
  const FeasibilityChecker& ck = *checker_;
  PlannerProgress progress;
  progress.bestCostFn = [this]() {
    return goal_ >= 0 ? nodes_[static_cast<std::size_t>(goal_)].g
                      : std::numeric_limits<double>::infinity();
  };
  const std::uint64_t start = stats_.iterations;
  const auto cmp = [](const auto& a, const auto& b) { return worse(a, b); };
  const bool reopen = exactStates() && params_.astar.weight == 1;
  PlannerStatus status = PlannerStatus::Timeout;
  while (goal_ < 0) {
    progress.iterations = stats_.iterations - start;
    progress.elapsedSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ptc(progress)) break;
    if (open_.empty()) {
      status = PlannerStatus::Exhausted;
      exhausted_ = true;
      break;
    }
    if (static_cast<double>(nodes_.size()) >= params_.astar.maxNodes) {
      status = PlannerStatus::MemoryLimit;
      break;
    }
    std::pop_heap(open_.begin(), open_.end(), cmp);
    const OpenEntry e = open_.back();
    open_.pop_back();
    Node& cur = nodes_[static_cast<std::size_t>(e.node)];
    if (cur.closed || e.f > cur.g + params_.astar.weight * e.h + 1e-12) continue;  // stale entry
    cur.closed = true;
    ++stats_.iterations;
    if (problem_.goal.contains(cur.support.xy())) {
      goal_ = e.node;
      break;
    }
    const Footstep sup = cur.support;
    const Footstep swg = swingOf(e.node);
    const double g = cur.g;
    for (const Primitive& u : params_.catalogue.forSupport(sup.foot)) {
      Footstep cand = PrimitiveCatalogue::apply(sup, u);
      const auto z = ck.footstepHeight(cand.xy(), cand.theta);
      if (!z) {
        ++stats_.rejectedR1;
        continue;
      }
      cand.position.z() = *z;
      if (!ck.kinematicallyAdmissible(cand, sup)) {
        ++stats_.rejectedR2;
        continue;
      }
      const double g2 = g + ck.edgeCost(swg, cand);
      const Key key = keyOf(sup, cand);
      const auto it = index_.find(key);
      if (it != index_.end()) {
        const Node& old = nodes_[static_cast<std::size_t>(it->second)];
        // No re-expansion (weighted A*), but for exact states at w = 1: a consistent h never
        // improves a closed stance, and with an h only admissible (the 1e-6 merging can make
        // two summation orders read h on either side of a cell edge) re-expanding keeps the
        // optimum and the open list's bound.
        if (old.dead || old.g <= g2 || (old.closed && !reopen)) continue;
      }
      const auto h = ck.swingApex(swg, cand);
      if (!h) {
        ++stats_.rejectedSwing;
        continue;
      }
      if (!ck.bodyCollisionFree(sup, cand)) {
        ++stats_.rejectedBody;
        continue;
      }
      if (it != index_.end()) {
        Node& old = nodes_[static_cast<std::size_t>(it->second)];
        old.support = cand;
        old.g = g2;
        old.apex = static_cast<float>(*h);
        old.parent = e.node;
        old.closed = false;
        push(it->second);
      } else {
        const auto id = static_cast<std::int32_t>(nodes_.size());
        nodes_.push_back({cand, g2, static_cast<float>(*h), e.node, false, false});
        index_.emplace(key, id);
        push(id);
        ++stats_.added;
      }
    }
  }
  stats_.planningSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (goal_ >= 0) {
    message_.clear();
    return PlannerStatus::ExactSolution;
  }
  if (status == PlannerStatus::Exhausted)
    message_ = "the goal region is unreachable: every reachable stance was expanded";
  else if (status == PlannerStatus::MemoryLimit)
    message_ = "node cap astar_max_nodes reached without a plan";
  else
    message_ = "no footstep reached the goal region within the budget";
  return status;
}

std::optional<FootstepPlan> AStarFootstepPlanner::bestPlan() const {
  if (goal_ < 0) return std::nullopt;
  std::vector<std::int32_t> branch;
  for (std::int32_t n = goal_; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent)
    branch.push_back(n);
  std::reverse(branch.begin(), branch.end());
  FootstepPlan plan;
  plan.footsteps.push_back(rootSwing_);
  for (std::int32_t n : branch)
    plan.footsteps.push_back(nodes_[static_cast<std::size_t>(n)].support);
  for (std::size_t i = 1; i < branch.size(); ++i) {
    const Node& x = nodes_[static_cast<std::size_t>(branch[i])];
    plan.steps.push_back(checker_->trajectory(swingOf(branch[i - 1]), x.support, x.apex));
  }
  return plan;
}

PlannerStatistics AStarFootstepPlanner::statistics() const {
  PlannerStatistics s = stats_;
  s.treeSize = nodes_.size();
  s.goalVertices = goal_ >= 0 ? 1 : 0;
  s.bestCost = goal_ >= 0 ? nodes_[static_cast<std::size_t>(goal_)].g
                          : std::numeric_limits<double>::infinity();
  s.memory.vertexBytes = nodes_.capacity() * sizeof(Node) + open_.capacity() * sizeof(OpenEntry) +
                         index_.size() * (sizeof(Key) + sizeof(std::int32_t) + 2 * sizeof(void*));
  s.memory.aliveVertices = nodes_.size();
  return s;
}

}  // namespace wos::planning
